# Closed-loop integration tests (test/closed_loop): vehicle link (simulator) + belief tracker +
# planner as processes on loopback, each test on a leased DDS domain id of its own.
#
#   include(closed_loop/closed_loop_tests.cmake)   # after find_package of the node packages
#
# Skipped (with a message) when a node package was not found.
include_guard(GLOBAL)
set(_DVPF_CL_DIR ${CMAKE_CURRENT_LIST_DIR})

if(NOT dvpf_vehicle_link_FOUND OR NOT dvpf_estimator_FOUND OR NOT dvpf_planner_FOUND
   OR NOT dvpf_latency_FOUND)
  message(STATUS "closed_loop tests skipped: dvpf_vehicle_link, dvpf_estimator, dvpf_planner or "
                 "dvpf_latency not found")
  return()
endif()

dvpf_add_gtest(dvpf_closed_loop_test
  SOURCES ${_DVPF_CL_DIR}/closed_loop_test.cpp
  LIBS dvpf_planner::node dvpf_latency::dvpf_latency dvpf_transport::dvpf_transport
       dvpf_transport_dds::dvpf_transport_dds)
target_compile_definitions(dvpf_closed_loop_test PRIVATE
  DVPF_VEHICLE_LINK_EXE="${dvpf_vehicle_link_EXECUTABLE}"
  DVPF_BELIEF_TRACKER_EXE="${dvpf_belief_tracker_EXECUTABLE}"
  DVPF_PLANNER_EXE="${dvpf_planner_EXECUTABLE}"
  DVPF_COMMAND_LATENCY_EXE="${dvpf_command_latency_EXECUTABLE}")
if(dvpf_learner_FOUND)
  target_compile_definitions(dvpf_closed_loop_test PRIVATE
    DVPF_LEARNER_SERVICE_EXE="${dvpf_learner_service_EXECUTABLE}")
else()
  message(STATUS "closed_loop: dvpf_learner not found, the learned-field test is skipped")
endif()

# The vehicle-limits loop on the real flights (issue 12): one test per vendor.
if(dvpf_learner_FOUND)
  dvpf_add_gtest(dvpf_vehicle_limits_loop_test
    SOURCES ${_DVPF_CL_DIR}/vehicle_limits_test.cpp
    LIBS dvpf_transport::dvpf_transport dvpf_transport_dds::dvpf_transport_dds)
  target_compile_definitions(dvpf_vehicle_limits_loop_test PRIVATE
    DVPF_VEHICLE_LINK_EXE="${dvpf_vehicle_link_EXECUTABLE}"
    DVPF_BELIEF_TRACKER_EXE="${dvpf_belief_tracker_EXECUTABLE}"
    DVPF_PLANNER_EXE="${dvpf_planner_EXECUTABLE}"
    DVPF_LEARNER_SERVICE_EXE="${dvpf_learner_service_EXECUTABLE}"
    DVPF_REAL_FLIGHTS_DIR="${_DVPF_CL_DIR}/../../../shared/data/real_flights")
endif()
