# `./dvpf demo --quick` end to end (scripts/demo.sh on the installed executables) and the
# report it writes, checked in headless Chromium: test/demo/demo_e2e_test.py. Included by
# test/CMakeLists.txt; skipped (with a message) when a package the demo runs was not found.
include_guard(GLOBAL)
set(_DVPF_DEMO_DIR ${CMAKE_CURRENT_LIST_DIR})
get_filename_component(_DVPF_REPO ${_DVPF_DEMO_DIR}/../.. ABSOLUTE)

# The report's Python port of the path metrics (no executables needed).
add_test(NAME dvpf_demo_flight_metrics_test
  COMMAND /usr/bin/python3 ${_DVPF_DEMO_DIR}/flight_metrics_test.py --root ${_DVPF_REPO})

foreach(_pkg dvpf_launch dvpf_sim dvpf_vehicle_link dvpf_estimator dvpf_planner dvpf_learner
             dvpf_topic dvpf_latency dvpf_bag)
  if(NOT ${_pkg}_FOUND)
    message(STATUS "demo end-to-end test skipped: ${_pkg} not found")
    return()
  endif()
endforeach()
# demo.sh finds the executables on PATH: the bin folders of the installed packages.
set(_dirs "")
foreach(_exe dvpf_launch dvpf_sim dvpf_vehicle_link dvpf_planner dvpf_command_latency
             dvpf_belief_tracker dvpf_perception dvpf_learn dvpf_learner_service
             dvpf_learner_client dvpf_topic dvpf_domain_lease dvpf_bag)
  if(NOT ${_exe}_EXECUTABLE)
    message(STATUS "demo end-to-end test skipped: ${_exe}_EXECUTABLE not set")
    return()
  endif()
  get_filename_component(_d ${${_exe}_EXECUTABLE} DIRECTORY)
  list(APPEND _dirs ${_d})
endforeach()
list(REMOVE_DUPLICATES _dirs)
list(TRANSFORM _dirs PREPEND "--path-dir=")
add_test(NAME dvpf_demo_e2e_test
  COMMAND /usr/bin/python3 ${_DVPF_DEMO_DIR}/demo_e2e_test.py --root ${_DVPF_REPO} ${_dirs})
# The quick demo takes about 2-3 minutes on 2 cores; the budget covers a loaded machine.
set_tests_properties(dvpf_demo_e2e_test PROPERTIES TIMEOUT 480 RUN_SERIAL TRUE)
# Ctrl-C during a flight: a clean stop (exit 130, the stage named) and no process left.
add_test(NAME dvpf_demo_interrupt_test
  COMMAND /usr/bin/python3 ${_DVPF_DEMO_DIR}/demo_e2e_test.py --root ${_DVPF_REPO} ${_dirs}
          --interrupt-in demonstrations)
set_tests_properties(dvpf_demo_interrupt_test PROPERTIES TIMEOUT 240 RUN_SERIAL TRUE)
# A stage that fails with the system up: exit 1, the stage and the reason named, no process left.
add_test(NAME dvpf_demo_failing_stage_test
  COMMAND /usr/bin/python3 ${_DVPF_DEMO_DIR}/demo_e2e_test.py --root ${_DVPF_REPO} ${_dirs}
          --fail-at learn_transition)
set_tests_properties(dvpf_demo_failing_stage_test PROPERTIES TIMEOUT 240 RUN_SERIAL TRUE)
