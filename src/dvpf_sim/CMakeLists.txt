cmake_minimum_required(VERSION 3.16)
project(dvpf_sim VERSION 0.1.0 LANGUAGES CXX)

include(${CMAKE_CURRENT_LIST_DIR}/../../cmake/DvpfCommon.cmake)

find_package(Eigen3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
# Only PCL common: the camera's point type. No other PCL module is used.
find_package(PCL 1.10 REQUIRED COMPONENTS common)

add_library(dvpf_sim SHARED
  src/quadrotor_model.cpp
  src/flight_controller.cpp
  src/wind_field.cpp
  src/mocap.cpp
  src/control_noise.cpp
  src/world.cpp
  src/world_io.cpp
  src/world_generator.cpp
  src/simulator.cpp
  src/rgbd_camera.cpp
  src/occupancy_grid.cpp
  src/path_planner.cpp
  src/circle_expert.cpp
  src/goal_expert.cpp
  src/demonstration.cpp
  src/dataset.cpp
  src/params_io.cpp)
add_library(dvpf_sim::dvpf_sim ALIAS dvpf_sim)
dvpf_project_target(dvpf_sim)
target_include_directories(dvpf_sim PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_include_directories(dvpf_sim SYSTEM PUBLIC ${PCL_INCLUDE_DIRS})
target_link_libraries(dvpf_sim PUBLIC Eigen3::Eigen ${PCL_LIBRARIES} PRIVATE yaml-cpp)
# The library is built with -march=${DVPF_MARCH}; pin Eigen's static alignment so fixed-size
# Eigen members (Vector4d, Quaterniond) have the same layout in consumers built without it.
target_compile_definitions(dvpf_sim PUBLIC EIGEN_MAX_STATIC_ALIGN_BYTES=16)

add_executable(dvpf_sim_main apps/dvpf_sim_main.cpp)
set_target_properties(dvpf_sim_main PROPERTIES OUTPUT_NAME dvpf_sim)
dvpf_project_target(dvpf_sim_main)
target_link_libraries(dvpf_sim_main PRIVATE dvpf_sim yaml-cpp)

install(DIRECTORY include/ DESTINATION include)
install(TARGETS dvpf_sim EXPORT dvpf_simTargets
  LIBRARY DESTINATION lib ARCHIVE DESTINATION lib RUNTIME DESTINATION bin
  INCLUDES DESTINATION include)
install(TARGETS dvpf_sim_main RUNTIME DESTINATION bin)
install(EXPORT dvpf_simTargets NAMESPACE dvpf_sim:: DESTINATION share/dvpf_sim/cmake)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/dvpf_simConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/dvpf_simConfig.cmake INSTALL_DESTINATION share/dvpf_sim/cmake)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/dvpf_simConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/dvpf_simConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/dvpf_simConfigVersion.cmake DESTINATION share/dvpf_sim/cmake)
install(FILES package.xml DESTINATION share/dvpf_sim)

include(CTest)
if(BUILD_TESTING)
  set(DVPF_SIM_TESTS
    quadrotor_model flight_controller wind_field mocap control_noise world world_io
    world_generator simulator rgbd_camera occupancy_grid path_planner circle_expert goal_expert
    demonstration dataset params_io)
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
  add_executable(dvpf_sim_bench bench/simulator_bench.cpp)
  dvpf_project_target(dvpf_sim_bench)
  target_link_libraries(dvpf_sim_bench PRIVATE dvpf_sim benchmark::benchmark benchmark::benchmark_main)
  install(TARGETS dvpf_sim_bench RUNTIME DESTINATION lib/dvpf_sim)
endif()
