cmake_minimum_required(VERSION 3.22)
project(dvpf_learner VERSION 0.1.0 LANGUAGES CXX)
find_package(dvpf_cmake REQUIRED)

dvpf_find_package(dvpf_core)
dvpf_find_package(dvpf_io)
dvpf_find_package(dvpf_transport)
dvpf_find_package(dvpf_transport_dds)
dvpf_find_package(dvpf_node)          # common node main, YAML params, heartbeat
dvpf_find_package(dvpf_msg_codec)     # conversions, the agreed PolicyField layout
dvpf_find_package(dvpf_hdf5)          # dvpf_learn export
dvpf_find_package(dvpf_bag)           # --demos BAG_DIR: a recorded flight as a demonstration

# The learning jobs as a library (no argument parsing, no files): tests call them directly.
dvpf_add_library(dvpf_learner_lib STATIC NO_INSTALL
  SOURCES src/transition_job.cpp src/reward_job.cpp src/evaluate_job.cpp src/demo_source.cpp
          src/job_options.cpp
  PUBLIC dvpf_core::dvpf_core dvpf_io::dvpf_io dvpf_bag::dvpf_bag)

# dvpf_learn: one source file per subcommand (src/<name>_command.cpp), registered in main.cpp.
file(GLOB DVPF_LEARN_COMMANDS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*_command.cpp)
dvpf_add_executable(dvpf_learn SOURCES src/main.cpp ${DVPF_LEARN_COMMANDS}
  LIBS dvpf_learner_lib dvpf_hdf5::dvpf_hdf5)

# The learner service: the jobs behind DDS topics (no vendor code: the executable links the
# factory, the unit tests the in-process transport).
# Its dispatch and jobs, its YAML parameters and its request parameters: one file each.
dvpf_add_library(dvpf_learner_service_lib STATIC NO_INSTALL
  SOURCES src/learner_service.cpp src/service_params.cpp src/request_params.cpp
  PUBLIC dvpf_learner_lib dvpf_node::dvpf_node dvpf_msg_codec::dvpf_msg_codec
         dvpf_transport::dvpf_transport)
# The learner version every published model and field carries in its provenance: the package
# version and, in a git checkout, "+<commit>" of the sources at configure time (a build from an
# exported tree, e.g. a docker stage without .git, says the package version alone).
set(DVPF_LEARNER_VERSION "${PROJECT_VERSION}")
find_package(Git QUIET)
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --short=12 HEAD
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR} OUTPUT_VARIABLE _dvpf_commit
    RESULT_VARIABLE _dvpf_git_rc OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(_dvpf_git_rc EQUAL 0 AND _dvpf_commit)
    string(APPEND DVPF_LEARNER_VERSION "+${_dvpf_commit}")
  endif()
endif()
set_source_files_properties(src/learner_service.cpp PROPERTIES
  COMPILE_DEFINITIONS "DVPF_LEARNER_VERSION=\"${DVPF_LEARNER_VERSION}\"")
message(STATUS "dvpf_learner: learner version ${DVPF_LEARNER_VERSION}")
dvpf_add_executable(dvpf_learner_service SOURCES src/service_main.cpp
  LIBS dvpf_learner_service_lib dvpf_transport_dds::dvpf_transport_dds)

# The command-line client of the service (one request, progress, reply metrics).
dvpf_add_executable(dvpf_learner_client SOURCES src/client_main.cpp
  LIBS dvpf_node::dvpf_node dvpf_transport::dvpf_transport dvpf_transport_dds::dvpf_transport_dds)

include(CTest)
if(BUILD_TESTING)
  find_package(dvpf_testing REQUIRED)
  foreach(t transition_job reward_job table1_real_flights table2_real_flights cli reward_cli)
    dvpf_add_gtest(dvpf_learner_${t}_test SOURCES test/${t}_test.cpp LIBS dvpf_learner_lib)
    target_compile_definitions(dvpf_learner_${t}_test PRIVATE
      DVPF_REAL_FLIGHTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../../shared/data/real_flights"
      DVPF_LEARN_EXE="$<TARGET_FILE:dvpf_learn>")
  endforeach()
  add_dependencies(dvpf_learner_cli_test dvpf_learn)
  # --demos BAG_DIR: a bag written with BagWriter, read through the learner's loader, equals
  # the demonstration read from `dvpf_bag export --csv` of it (CLI and learner service); the
  # error cases.
  dvpf_add_gtest(dvpf_learner_bag_demos_test SOURCES test/bag_demos_test.cpp
    LIBS dvpf_learner_service_lib)
  target_compile_definitions(dvpf_learner_bag_demos_test PRIVATE
    DVPF_BAG_EXE="${dvpf_bag_EXECUTABLE}" DVPF_LEARN_EXE="$<TARGET_FILE:dvpf_learn>")
  add_dependencies(dvpf_learner_bag_demos_test dvpf_learn)
  # Issue 10's targets on simulated whole flights (the simulator is a test dependency only).
  dvpf_find_package(dvpf_sim)
  dvpf_add_gtest(dvpf_learner_transition_targets_test SOURCES test/transition_targets_test.cpp
    LIBS dvpf_learner_lib dvpf_sim::dvpf_sim)
  add_dependencies(dvpf_learner_reward_cli_test dvpf_learn)
  # Learner service: in-process unit test; DDS test (the executable, Cyclone, a leased domain).
  foreach(t learner_service learner_service_dds)
    dvpf_add_gtest(dvpf_learner_${t}_test SOURCES test/${t}_test.cpp
      LIBS dvpf_learner_service_lib dvpf_transport_dds::dvpf_transport_dds)
    target_compile_definitions(dvpf_learner_${t}_test PRIVATE
      DVPF_LEARNER_SERVICE_EXE="$<TARGET_FILE:dvpf_learner_service>"
      DVPF_LEARNER_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
      DVPF_EXPECTED_LEARNER_VERSION="${DVPF_LEARNER_VERSION}")
    add_dependencies(dvpf_learner_${t}_test dvpf_learner_service)
  endforeach()
  # One bad option value refused alike by dvpf_learn, the YAML parameters and a request.
  dvpf_add_gtest(dvpf_learner_job_options_test SOURCES test/job_options_test.cpp
    LIBS dvpf_learner_service_lib dvpf_transport::dvpf_transport)
  target_compile_definitions(dvpf_learner_job_options_test PRIVATE
    DVPF_LEARN_EXE="$<TARGET_FILE:dvpf_learn>")
  add_dependencies(dvpf_learner_job_options_test dvpf_learn)
  dvpf_add_gtest(dvpf_learner_client_dds_test SOURCES test/learner_client_dds_test.cpp
    LIBS dvpf_transport::dvpf_transport)
  target_compile_definitions(dvpf_learner_client_dds_test PRIVATE
    DVPF_LEARNER_SERVICE_EXE="$<TARGET_FILE:dvpf_learner_service>"
    DVPF_LEARNER_CLIENT_EXE="$<TARGET_FILE:dvpf_learner_client>")
  add_dependencies(dvpf_learner_client_dds_test dvpf_learner_service dvpf_learner_client)
  add_test(NAME dvpf_learner_client_help COMMAND dvpf_learner_client --help)
  add_test(NAME dvpf_learner_service_help COMMAND dvpf_learner_service --help)
  add_test(NAME dvpf_learner_service_default_params COMMAND dvpf_learner_service
    --params ${CMAKE_CURRENT_SOURCE_DIR}/config/learner_service.yaml --print-params)
  add_test(NAME dvpf_learn_help COMMAND dvpf_learn transition --help)
  add_test(NAME dvpf_learn_reward_help COMMAND dvpf_learn reward --help)
  add_test(NAME dvpf_learn_evaluate_help COMMAND dvpf_learn evaluate --help)
  add_test(NAME dvpf_learn_export_help COMMAND dvpf_learn export --help)
  add_test(NAME dvpf_learn_rejects_unknown_option COMMAND dvpf_learn transition --bogus)
  set_tests_properties(dvpf_learn_rejects_unknown_option PROPERTIES WILL_FAIL TRUE)
endif()

dvpf_package()
