cmake_minimum_required(VERSION 3.22)
project(dvpf_learner VERSION 0.1.0 LANGUAGES CXX)
include(${CMAKE_CURRENT_LIST_DIR}/../../cmake/DvpfCommon.cmake)

find_package(dvpf_core REQUIRED)
find_package(dvpf_io REQUIRED)
find_package(dvpf_transport REQUIRED)
find_package(dvpf_transport_dds REQUIRED)
find_package(dvpf_estimator REQUIRED)     # conversions (estimator::logic)
find_package(dvpf_node REQUIRED)          # common node main, YAML params, heartbeat
find_package(dvpf_planner REQUIRED)       # policy_field_codec (the agreed PolicyField layout)
include(GNUInstallDirs)
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")

# The learning jobs as a library (no argument parsing, no files): tests call them directly.
add_library(dvpf_learner_lib STATIC src/transition_job.cpp src/reward_job.cpp src/evaluate_job.cpp)
dvpf_project_target(dvpf_learner_lib)
target_include_directories(dvpf_learner_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(dvpf_learner_lib PUBLIC dvpf_core::dvpf_core dvpf_io::dvpf_io)

# dvpf_learn: one source file per subcommand (src/<name>_command.cpp), registered in main.cpp.
add_executable(dvpf_learn src/main.cpp src/transition_command.cpp src/reward_command.cpp
  src/evaluate_command.cpp)
dvpf_project_target(dvpf_learn)
target_link_libraries(dvpf_learn PRIVATE dvpf_learner_lib)

# The learner service: the jobs behind DDS topics (no vendor code: the executable links the
# factory, the unit tests the in-process transport).
add_library(dvpf_learner_service_lib STATIC src/learner_service.cpp)
dvpf_project_target(dvpf_learner_service_lib)
target_link_libraries(dvpf_learner_service_lib PUBLIC dvpf_learner_lib
  dvpf_node::dvpf_node dvpf_estimator::logic dvpf_planner::logic
  dvpf_transport::dvpf_transport)
add_executable(dvpf_learner_service src/service_main.cpp)
dvpf_project_target(dvpf_learner_service)
target_link_libraries(dvpf_learner_service PRIVATE dvpf_learner_service_lib
  dvpf_transport_dds::dvpf_transport_dds)

# The command-line client of the service (one request, progress, reply metrics).
add_executable(dvpf_learner_client src/client_main.cpp)
dvpf_project_target(dvpf_learner_client)
target_link_libraries(dvpf_learner_client PRIVATE dvpf_node::dvpf_node
  dvpf_transport::dvpf_transport dvpf_transport_dds::dvpf_transport_dds)

install(TARGETS dvpf_learn dvpf_learner_service dvpf_learner_client RUNTIME DESTINATION bin)
install(DIRECTORY config/ DESTINATION share/dvpf_learner/config)
install(FILES package.xml DESTINATION share/dvpf_learner)

include(CTest)
if(BUILD_TESTING)
  foreach(t transition_job reward_job table1_real_flights table2_real_flights cli reward_cli)
    dvpf_add_gtest(dvpf_learner_${t}_test SOURCES test/${t}_test.cpp LIBS dvpf_learner_lib)
    target_compile_definitions(dvpf_learner_${t}_test PRIVATE
      DVPF_REAL_FLIGHTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../../shared/data/real_flights"
      DVPF_LEARN_EXE="$<TARGET_FILE:dvpf_learn>")
  endforeach()
  add_dependencies(dvpf_learner_cli_test dvpf_learn)
  add_dependencies(dvpf_learner_reward_cli_test dvpf_learn)
  # Learner service: in-process unit test; DDS test (the executable, Cyclone, a leased domain).
  foreach(t learner_service learner_service_dds)
    dvpf_add_gtest(dvpf_learner_${t}_test SOURCES test/${t}_test.cpp
      LIBS dvpf_learner_service_lib dvpf_transport_dds::dvpf_transport_dds)
    target_compile_definitions(dvpf_learner_${t}_test PRIVATE
      DVPF_LEARNER_SERVICE_EXE="$<TARGET_FILE:dvpf_learner_service>"
      DVPF_LEARNER_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
    add_dependencies(dvpf_learner_${t}_test dvpf_learner_service)
  endforeach()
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
  add_test(NAME dvpf_learn_rejects_unknown_option COMMAND dvpf_learn transition --bogus)
  set_tests_properties(dvpf_learn_rejects_unknown_option PROPERTIES WILL_FAIL TRUE)
endif()

# A package config so other packages (the integration tests) can find the executables.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/dvpf_learnerConfig.cmake
  "get_filename_component(_dvpf_learner_prefix \"\${CMAKE_CURRENT_LIST_DIR}/../../..\" ABSOLUTE)\n"
  "set(dvpf_learner_LEARN_EXECUTABLE \"\${_dvpf_learner_prefix}/bin/dvpf_learn\")\n"
  "set(dvpf_learner_SERVICE_EXECUTABLE \"\${_dvpf_learner_prefix}/bin/dvpf_learner_service\")\n")
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/dvpf_learnerConfig.cmake
  DESTINATION share/dvpf_learner/cmake)
