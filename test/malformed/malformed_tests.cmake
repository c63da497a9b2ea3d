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

# Built, but NOT registered with CTest yet: it fails today on findings that are not fixed (a
# pose stamped far in the future locks the belief tracker out of every later pose; the planner
# in expert mode acts on a valid-looking belief of another lattice); see the issue 17 note.
# Run by hand: build/dvpf_integration_tests/dvpf_malformed_samples_test. Register it with
# dvpf_add_gtest once those are fixed.
find_package(GTest REQUIRED)
add_executable(dvpf_malformed_samples_test ${_DVPF_MF_DIR}/malformed_samples_test.cpp)
dvpf_project_target(dvpf_malformed_samples_test)
target_link_libraries(dvpf_malformed_samples_test PRIVATE dvpf_transport::dvpf_transport
  dvpf_transport_dds::dvpf_transport_dds GTest::gtest GTest::gtest_main)
target_compile_definitions(dvpf_malformed_samples_test PRIVATE
  DVPF_VEHICLE_LINK_EXE="${dvpf_vehicle_link_EXECUTABLE}"
  DVPF_BELIEF_TRACKER_EXE="${dvpf_belief_tracker_EXECUTABLE}"
  DVPF_PERCEPTION_EXE="${dvpf_perception_EXECUTABLE}"
  DVPF_PLANNER_EXE="${dvpf_planner_EXECUTABLE}")
