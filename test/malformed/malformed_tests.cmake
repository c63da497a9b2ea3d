# Malformed samples on the wire (test/malformed): vehicle link (camera on), perception, belief
# tracker and planner as processes; a rogue participant (Cyclone, then Fast DDS) injects
# corrupted samples on every input. On a leased DDS domain id.
#
#   include(malformed/malformed_tests.cmake)   # after find_package of the node packages
include_guard(GLOBAL)
set(_DVPF_MF_DIR ${CMAKE_CURRENT_LIST_DIR})

if(NOT dvpf_vehicle_link_FOUND OR NOT dvpf_estimator_FOUND OR NOT dvpf_planner_FOUND)
  message(STATUS "malformed tests skipped: dvpf_vehicle_link, dvpf_estimator or dvpf_planner not found")
  return()
endif()

dvpf_add_gtest(dvpf_malformed_samples_test
  SOURCES ${_DVPF_MF_DIR}/malformed_samples_test.cpp
  LIBS dvpf_transport::dvpf_transport dvpf_transport_dds::dvpf_transport_dds)
target_compile_definitions(dvpf_malformed_samples_test PRIVATE
  DVPF_VEHICLE_LINK_EXE="${dvpf_vehicle_link_EXECUTABLE}"
  DVPF_BELIEF_TRACKER_EXE="${dvpf_belief_tracker_EXECUTABLE}"
  DVPF_PERCEPTION_EXE="${dvpf_perception_EXECUTABLE}"
  DVPF_PLANNER_EXE="${dvpf_planner_EXECUTABLE}")
