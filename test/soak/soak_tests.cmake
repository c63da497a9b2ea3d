# The 2-minute soak (scripts/soak.sh --check): the full closed loop (vehicle link with camera,
# perception, belief tracker, planner, learner service retraining every minute) on a leased
# domain, with the soak's bounds asserted: RSS growth, constant fds and threads, latency per
# window, no failsafe, no dropped command. The 30-minute run is the same script by hand.
# Included by test/CMakeLists.txt; skipped (with a message) when a package it runs is missing.
include_guard(GLOBAL)
get_filename_component(_DVPF_SOAK_REPO ${CMAKE_CURRENT_LIST_DIR}/../.. ABSOLUTE)
foreach(_pkg dvpf_sim dvpf_vehicle_link dvpf_estimator dvpf_planner dvpf_learner dvpf_topic
             dvpf_latency)
  if(NOT ${_pkg}_FOUND)
    message(STATUS "soak test skipped: ${_pkg} not found")
    return()
  endif()
endforeach()
# The script runs the installed executables (colcon's install base: one prefix per package).
get_filename_component(_DVPF_SOAK_INSTALL ${CMAKE_INSTALL_PREFIX}/.. ABSOLUTE)
add_test(NAME dvpf_soak_2min
  COMMAND bash ${_DVPF_SOAK_REPO}/scripts/soak.sh --duration-s 120 --window-s 60 --retrain-s 60
          --warmup-s 10 --check --install-base ${_DVPF_SOAK_INSTALL}
          --out ${CMAKE_CURRENT_BINARY_DIR}/soak_2min)
# Latency bounds: alone on the machine (as the demo test), not beside the parallel suite.
set_tests_properties(dvpf_soak_2min PROPERTIES TIMEOUT 420 RUN_SERIAL TRUE)
