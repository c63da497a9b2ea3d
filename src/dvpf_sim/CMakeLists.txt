cmake_minimum_required(VERSION 3.22)
project(dvpf_sim VERSION 0.1.0 LANGUAGES CXX)
find_package(dvpf_cmake REQUIRED)

dvpf_find_package(dvpf_core)   # angles, durations, the reference-tracking law
dvpf_find_package(dvpf_io)     # the demonstration CSV writer, the YAML reading base
dvpf_find_package(Eigen3 NO_MODULE)
dvpf_find_package(yaml-cpp)
# Only PCL common: the camera's point type. No other PCL module is used.
dvpf_find_package(PCL 1.10 COMPONENTS common)

file(GLOB DVPF_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
dvpf_add_library(dvpf_sim SOURCES ${DVPF_SIM_SOURCES} SYSTEM_INCLUDES ${PCL_INCLUDE_DIRS}
  PUBLIC dvpf_core::dvpf_core dvpf_io::dvpf_io Eigen3::Eigen ${PCL_LIBRARIES} PRIVATE yaml-cpp)

dvpf_add_executable(dvpf_sim_main SOURCES apps/dvpf_sim_main.cpp OUTPUT_NAME dvpf_sim
  LIBS dvpf_sim dvpf_io::dvpf_io yaml-cpp)

include(CTest)
if(BUILD_TESTING)
  find_package(dvpf_testing REQUIRED)
  set(DVPF_SIM_TESTS
    quadrotor_model flight_controller wind_field mocap control_noise world world_io
    world_generator simulator rgbd_camera occupancy_grid path_planner circle_expert goal_expert
    demonstration dataset params_io response_error whole_flight_expert)
  foreach(t ${DVPF_SIM_TESTS})
    dvpf_add_gtest(${t}_test SOURCES test/${t}_test.cpp LIBS dvpf_sim yaml-cpp)
    target_compile_definitions(${t}_test PRIVATE
      DVPF_REAL_FLIGHTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../../shared/data/real_flights")
  endforeach()
  add_test(NAME dvpf_sim_cli_help COMMAND dvpf_sim_main --help)
  add_test(NAME dvpf_sim_cli_rejects_unknown_option COMMAND dvpf_sim_main dataset --bogus)
  set_tests_properties(dvpf_sim_cli_rejects_unknown_option PROPERTIES WILL_FAIL TRUE)
endif()

find_package(benchmark QUIET)
if(benchmark_FOUND)
  dvpf_add_executable(dvpf_sim_bench SOURCES bench/simulator_bench.cpp
    LIBS dvpf_sim benchmark::benchmark benchmark::benchmark_main
    DESTINATION ${CMAKE_INSTALL_LIBDIR}/dvpf_sim)
endif()

dvpf_package()
