cmake_minimum_required(VERSION 3.16)
project(dvpf_planner VERSION 0.1.0 LANGUAGES CXX)
include(${CMAKE_CURRENT_LIST_DIR}/../../cmake/DvpfCommon.cmake)

# The planner: pure decision logic (dvpf / vanilla / expert), policy-field codec, demonstration
# recorder, the node (transport adapter), dvpf_planner and the latency probe
# dvpf_command_latency.
include(GNUInstallDirs)
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
set(CMAKE_INSTALL_RPATH_USE_LINK_PATH TRUE)
find_package(dvpf_core REQUIRED)
find_package(dvpf_io REQUIRED)
find_package(dvpf_sim REQUIRED)
find_package(dvpf_transport REQUIRED)
find_package(dvpf_transport_dds REQUIRED)
find_package(dvpf_estimator REQUIRED)
find_package(dvpf_node REQUIRED)

# The circle expert on dvpf_sim's CircleTrajectory. Its own library: dvpf_sim's compile
# definition EIGEN_MAX_STATIC_ALIGN_BYTES=16 must not reach code that uses dvpf_core types.
add_library(dvpf_planner_circle SHARED src/circle_expert.cpp)
add_library(dvpf_planner::circle ALIAS dvpf_planner_circle)
set_target_properties(dvpf_planner_circle PROPERTIES EXPORT_NAME circle)
dvpf_project_target(dvpf_planner_circle)
target_include_directories(dvpf_planner_circle PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(dvpf_planner_circle PRIVATE dvpf_sim::dvpf_sim)
target_compile_features(dvpf_planner_circle PUBLIC cxx_std_20)

# Pure logic: no transport calls, no clock.
add_library(dvpf_planner_logic SHARED
  src/planner.cpp src/policy_field_codec.cpp src/latency.cpp)
add_library(dvpf_planner::logic ALIAS dvpf_planner_logic)
set_target_properties(dvpf_planner_logic PROPERTIES EXPORT_NAME logic)
dvpf_project_target(dvpf_planner_logic)
target_include_directories(dvpf_planner_logic PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(dvpf_planner_logic PUBLIC dvpf_planner_circle dvpf_core::dvpf_core
  dvpf_estimator::logic)

# The node, its parameters and the demonstration recorder.
add_library(dvpf_planner_node SHARED src/params.cpp src/planner_node.cpp src/demo_recorder.cpp)
add_library(dvpf_planner::node ALIAS dvpf_planner_node)
set_target_properties(dvpf_planner_node PROPERTIES EXPORT_NAME node)
dvpf_project_target(dvpf_planner_node)
target_link_libraries(dvpf_planner_node PUBLIC dvpf_planner_logic dvpf_node::dvpf_node
  dvpf_io::dvpf_io)

add_executable(dvpf_planner src/main.cpp)
dvpf_project_target(dvpf_planner)
target_link_libraries(dvpf_planner PRIVATE dvpf_planner_node dvpf_transport_dds::dvpf_transport_dds)
add_executable(dvpf_command_latency src/latency_main.cpp)
dvpf_project_target(dvpf_command_latency)
target_link_libraries(dvpf_command_latency PRIVATE dvpf_planner_node
  dvpf_transport_dds::dvpf_transport_dds)

include(CTest)
if(BUILD_TESTING)
  dvpf_add_gtest(dvpf_planner_logic_test
    SOURCES test/planner_test.cpp test/policy_field_codec_test.cpp test/circle_expert_test.cpp
            test/latency_test.cpp
    LIBS dvpf_planner_logic)
  dvpf_add_gtest(dvpf_planner_node_test
    SOURCES test/params_test.cpp test/planner_node_test.cpp test/demo_recorder_test.cpp
    LIBS dvpf_planner_node)
  target_compile_definitions(dvpf_planner_node_test PRIVATE
    DVPF_PLANNER_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  add_test(NAME dvpf_planner_help COMMAND dvpf_planner --help)
  add_test(NAME dvpf_command_latency_help COMMAND dvpf_command_latency --help)
  add_test(NAME dvpf_planner_default_params COMMAND dvpf_planner
    --params ${CMAKE_CURRENT_SOURCE_DIR}/config/planner.yaml --print-params)
  add_test(NAME dvpf_planner_expert_params COMMAND dvpf_planner
    --params ${CMAKE_CURRENT_SOURCE_DIR}/config/planner_expert.yaml --print-params)
  add_test(NAME dvpf_planner_bad_mode COMMAND dvpf_planner --mode fly --print-params)
  set_tests_properties(dvpf_planner_bad_mode PROPERTIES WILL_FAIL TRUE)
endif()

include(CMakePackageConfigHelpers)
install(TARGETS dvpf_planner_circle dvpf_planner_logic dvpf_planner_node
  EXPORT dvpf_plannerTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS dvpf_planner dvpf_command_latency RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY config/ DESTINATION share/dvpf_planner/config)
install(EXPORT dvpf_plannerTargets NAMESPACE dvpf_planner:: DESTINATION share/dvpf_planner/cmake)
configure_package_config_file(cmake/dvpf_plannerConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/dvpf_plannerConfig.cmake INSTALL_DESTINATION share/dvpf_planner/cmake)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/dvpf_plannerConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/dvpf_plannerConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/dvpf_plannerConfigVersion.cmake DESTINATION share/dvpf_planner/cmake)
install(FILES package.xml DESTINATION share/dvpf_planner)
