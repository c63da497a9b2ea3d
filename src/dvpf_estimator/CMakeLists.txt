cmake_minimum_required(VERSION 3.16)
project(dvpf_estimator VERSION 0.1.0 LANGUAGES CXX)
include(${CMAKE_CURRENT_LIST_DIR}/../../cmake/DvpfCommon.cmake)

# Perception (point cloud -> voxel grid) and the belief tracker: pure logic in libraries,
# nodes that adapt DDS, executables dvpf_perception and dvpf_belief_tracker (the common node
# command line, YAML params and heartbeat come from dvpf_node).
include(GNUInstallDirs)
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
set(CMAKE_INSTALL_RPATH_USE_LINK_PATH TRUE)
find_package(Threads REQUIRED)
find_package(dvpf_core REQUIRED)
find_package(dvpf_io REQUIRED)
find_package(dvpf_transport REQUIRED)
find_package(dvpf_transport_dds REQUIRED)
find_package(dvpf_node REQUIRED)
find_package(yaml-cpp REQUIRED)
# Only PCL common: the point type of the voxelizer.
find_package(PCL 1.10 REQUIRED COMPONENTS common)

# Pure logic: message <-> core conversions, nominal model, voxelizer. No transport calls.
add_library(dvpf_estimator_logic SHARED
  src/conversions.cpp src/nominal_model.cpp src/voxelizer.cpp)
add_library(dvpf_estimator::logic ALIAS dvpf_estimator_logic)
set_target_properties(dvpf_estimator_logic PROPERTIES EXPORT_NAME logic)
dvpf_project_target(dvpf_estimator_logic)
target_include_directories(dvpf_estimator_logic PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_include_directories(dvpf_estimator_logic SYSTEM PUBLIC ${PCL_INCLUDE_DIRS})
target_link_libraries(dvpf_estimator_logic PUBLIC dvpf_core::dvpf_core
  dvpf_transport::dvpf_transport ${PCL_LIBRARIES})

# The nodes (transport adapters) and their parameters.
add_library(dvpf_estimator_nodes SHARED
  src/params.cpp src/belief_tracker_node.cpp src/perception_node.cpp)
add_library(dvpf_estimator::nodes ALIAS dvpf_estimator_nodes)
set_target_properties(dvpf_estimator_nodes PROPERTIES EXPORT_NAME nodes)
dvpf_project_target(dvpf_estimator_nodes)
target_link_libraries(dvpf_estimator_nodes PUBLIC dvpf_estimator_logic
  dvpf_node::dvpf_node dvpf_io::dvpf_io)

add_executable(dvpf_perception src/perception_main.cpp)
dvpf_project_target(dvpf_perception)
target_link_libraries(dvpf_perception PRIVATE dvpf_estimator_nodes
  dvpf_transport_dds::dvpf_transport_dds)
add_executable(dvpf_belief_tracker src/belief_tracker_main.cpp)
dvpf_project_target(dvpf_belief_tracker)
target_link_libraries(dvpf_belief_tracker PRIVATE dvpf_estimator_nodes
  dvpf_transport_dds::dvpf_transport_dds)

include(CTest)
if(BUILD_TESTING)
  dvpf_add_gtest(dvpf_estimator_logic_test
    SOURCES test/conversions_test.cpp test/voxelizer_test.cpp test/nominal_model_test.cpp
    LIBS dvpf_estimator_logic)
  dvpf_add_gtest(dvpf_estimator_nodes_test
    SOURCES test/params_test.cpp test/belief_tracker_node_test.cpp test/perception_node_test.cpp
    LIBS dvpf_estimator_nodes)
  target_compile_definitions(dvpf_estimator_nodes_test PRIVATE
    DVPF_ESTIMATOR_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  foreach(exe dvpf_perception dvpf_belief_tracker)
    add_test(NAME ${exe}_help COMMAND ${exe} --help)
  endforeach()
  add_test(NAME dvpf_perception_default_params COMMAND dvpf_perception
    --params ${CMAKE_CURRENT_SOURCE_DIR}/config/perception.yaml --print-params)
  add_test(NAME dvpf_belief_tracker_default_params COMMAND dvpf_belief_tracker
    --params ${CMAKE_CURRENT_SOURCE_DIR}/config/belief_tracker.yaml --print-params)
  add_test(NAME dvpf_belief_tracker_bad_params COMMAND dvpf_belief_tracker
    --params ${CMAKE_CURRENT_SOURCE_DIR}/test/bad_params.yaml)
  set_tests_properties(dvpf_belief_tracker_bad_params PROPERTIES WILL_FAIL TRUE)
endif()

include(CMakePackageConfigHelpers)
install(TARGETS dvpf_estimator_logic dvpf_estimator_nodes
  EXPORT dvpf_estimatorTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS dvpf_perception dvpf_belief_tracker RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY config/ DESTINATION share/dvpf_estimator/config)
install(EXPORT dvpf_estimatorTargets NAMESPACE dvpf_estimator::
  DESTINATION share/dvpf_estimator/cmake)
configure_package_config_file(cmake/dvpf_estimatorConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/dvpf_estimatorConfig.cmake
  INSTALL_DESTINATION share/dvpf_estimator/cmake)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/dvpf_estimatorConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/dvpf_estimatorConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/dvpf_estimatorConfigVersion.cmake
  DESTINATION share/dvpf_estimator/cmake)
install(FILES package.xml DESTINATION share/dvpf_estimator)
