cmake_minimum_required(VERSION 3.22)
project(dvpf_planner VERSION 0.1.0 LANGUAGES CXX)
find_package(dvpf_cmake REQUIRED)

# The planner: pure decision logic (dvpf / vanilla / expert), the node (transport adapter) and
# dvpf_planner. The policy-field codec and the conversions come from dvpf_msg_codec, the
# demonstration recorder from dvpf_io; the latency probe is dvpf_latency.
dvpf_find_package(dvpf_core)
dvpf_find_package(dvpf_io)
dvpf_find_package(dvpf_sim)
dvpf_find_package(dvpf_transport)
dvpf_find_package(dvpf_transport_dds)
dvpf_find_package(dvpf_msg_codec)
dvpf_find_package(dvpf_node)

# The circle expert on dvpf_sim's CircleTrajectory (dvpf_sim stays a private dependency).
dvpf_add_library(dvpf_planner_circle EXPORT_NAME circle SOURCES src/circle_expert.cpp
  PRIVATE dvpf_sim::dvpf_sim)

# Pure logic: no transport calls, no clock.
dvpf_add_library(dvpf_planner_logic EXPORT_NAME logic
  SOURCES src/planner.cpp src/field_update.cpp
  PUBLIC dvpf_planner_circle dvpf_core::dvpf_core dvpf_msg_codec::dvpf_msg_codec)

# The node and its parameters.
dvpf_add_library(dvpf_planner_node EXPORT_NAME node
  SOURCES src/params.cpp src/planner_node.cpp src/field_cache.cpp
  PUBLIC dvpf_planner_logic dvpf_node::dvpf_node dvpf_io::dvpf_io)

dvpf_add_executable(dvpf_planner SOURCES src/main.cpp
  LIBS dvpf_planner_node dvpf_transport_dds::dvpf_transport_dds)
# The operator's client of field_update: operator (approve / discard the pending field).
dvpf_add_executable(dvpf_field_approve SOURCES src/field_approve_main.cpp
  LIBS dvpf_node::dvpf_node dvpf_transport::dvpf_transport dvpf_transport_dds::dvpf_transport_dds)

include(CTest)
if(BUILD_TESTING)
  find_package(dvpf_testing REQUIRED)
  dvpf_add_gtest(dvpf_planner_logic_test
    SOURCES test/planner_test.cpp test/circle_expert_test.cpp
    LIBS dvpf_planner_logic dvpf_testing::dvpf_testing)
  dvpf_add_gtest(dvpf_planner_node_test
    SOURCES test/params_test.cpp test/planner_node_test.cpp test/field_update_test.cpp
    LIBS dvpf_planner_node dvpf_testing::dvpf_testing)
  target_compile_definitions(dvpf_planner_node_test PRIVATE
    DVPF_PLANNER_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  add_test(NAME dvpf_planner_help COMMAND dvpf_planner --help)
  add_test(NAME dvpf_field_approve_help COMMAND dvpf_field_approve --help)
  add_test(NAME dvpf_planner_default_params COMMAND dvpf_planner
    --params ${CMAKE_CURRENT_SOURCE_DIR}/config/planner.yaml --print-params)
  add_test(NAME dvpf_planner_expert_params COMMAND dvpf_planner
    --params ${CMAKE_CURRENT_SOURCE_DIR}/config/planner_expert.yaml --print-params)
  add_test(NAME dvpf_planner_bad_mode COMMAND dvpf_planner --mode fly --print-params)
  set_tests_properties(dvpf_planner_bad_mode PROPERTIES WILL_FAIL TRUE)
endif()

dvpf_package()
