cmake_minimum_required(VERSION 3.22)
project(dvpf_estimator VERSION 0.1.0 LANGUAGES CXX)
find_package(dvpf_cmake REQUIRED)

# Perception (point cloud -> voxel grid) and the belief tracker: pure logic in libraries,
# nodes that adapt DDS, executables dvpf_perception and dvpf_belief_tracker (the common node
# command line, YAML params and heartbeat come from dvpf_node).
dvpf_find_package(Threads)
dvpf_find_package(dvpf_core)
dvpf_find_package(dvpf_io)
dvpf_find_package(dvpf_transport)
dvpf_find_package(dvpf_transport_dds)
dvpf_find_package(dvpf_node)
dvpf_find_package(dvpf_msg_codec)
dvpf_find_package(yaml-cpp)
# Only PCL common: the point type of the voxelizer.
dvpf_find_package(PCL 1.10 COMPONENTS common)

# Pure logic: the voxelizer. No transport calls.
dvpf_add_library(dvpf_estimator_logic EXPORT_NAME logic SOURCES src/voxelizer.cpp
  SYSTEM_INCLUDES ${PCL_INCLUDE_DIRS}
  PUBLIC dvpf_core::dvpf_core dvpf_transport::dvpf_transport ${PCL_LIBRARIES}
  PRIVATE dvpf_msg_codec::dvpf_msg_codec)

# The nodes (transport adapters) and their parameters.
dvpf_add_library(dvpf_estimator_nodes EXPORT_NAME nodes
  SOURCES src/params.cpp src/belief_tracker_node.cpp src/perception_node.cpp
  PUBLIC dvpf_estimator_logic dvpf_msg_codec::dvpf_msg_codec dvpf_node::dvpf_node dvpf_io::dvpf_io)

dvpf_add_executable(dvpf_perception SOURCES src/perception_main.cpp
  LIBS dvpf_estimator_nodes dvpf_transport_dds::dvpf_transport_dds)
dvpf_add_executable(dvpf_belief_tracker SOURCES src/belief_tracker_main.cpp
  LIBS dvpf_estimator_nodes dvpf_transport_dds::dvpf_transport_dds)

include(CTest)
if(BUILD_TESTING)
  dvpf_add_gtest(dvpf_estimator_logic_test SOURCES test/voxelizer_test.cpp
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
  # use_sim_time (node::NodeClock) from the flag and the environment; a bad value is refused.
  add_test(NAME dvpf_belief_tracker_use_sim_time_flag
    COMMAND dvpf_belief_tracker --use-sim-time --print-params)
  set_tests_properties(dvpf_belief_tracker_use_sim_time_flag PROPERTIES
    PASS_REGULAR_EXPRESSION "use_sim_time: true")
  add_test(NAME dvpf_perception_use_sim_time_env COMMAND dvpf_perception --print-params)
  set_tests_properties(dvpf_perception_use_sim_time_env PROPERTIES
    ENVIRONMENT "DVPF_USE_SIM_TIME=yes" PASS_REGULAR_EXPRESSION "use_sim_time: true")
  add_test(NAME dvpf_belief_tracker_use_sim_time_env_refused
    COMMAND dvpf_belief_tracker --print-params)
  set_tests_properties(dvpf_belief_tracker_use_sim_time_env_refused PROPERTIES
    ENVIRONMENT "DVPF_USE_SIM_TIME=later"
    PASS_REGULAR_EXPRESSION "DVPF_USE_SIM_TIME='later': expected")
endif()

dvpf_package()
