# Two-host integration tests (test/two_host): network namespaces joined by a veth pair, the
# drone's nodes under dvpf_launch with a deployment file in one, dvpf_topic on the ground in
# the other. Need root (CI runs as root); skip with the reason otherwise.
#
# The issue-14 drills (TwoHostDrillTest) run on Cyclone DDS and mixed (drone Cyclone, ground
# Fast DDS) only, not all on Fast DDS: the 20-cut drill takes about 2 minutes a vendor pair
# and the whole-Fast-DDS two-host case is covered by TwoHostTest.
include_guard(GLOBAL)

if(NOT dvpf_vehicle_link_FOUND OR NOT dvpf_planner_FOUND OR NOT dvpf_topic_FOUND
   OR NOT dvpf_launch_FOUND)
  message(STATUS "two_host tests skipped: dvpf_vehicle_link, dvpf_planner, dvpf_topic or dvpf_launch not found")
  return()
endif()
dvpf_add_gtest(dvpf_two_host_test
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/two_host_test.cpp
  LIBS dvpf_planner::node dvpf_transport::dvpf_transport dvpf_transport_dds::dvpf_transport_dds)
target_compile_definitions(dvpf_two_host_test PRIVATE
  DVPF_VEHICLE_LINK_EXE="${dvpf_vehicle_link_EXECUTABLE}"
  DVPF_OPERATOR_EXE="${dvpf_operator_EXECUTABLE}"
  DVPF_PLANNER_EXE="${dvpf_planner_EXECUTABLE}"
  DVPF_TOPIC_EXE="${dvpf_topic_EXECUTABLE}"
  DVPF_LAUNCH_EXE="${dvpf_launch_EXECUTABLE}")
if(dvpf_learner_FOUND)
  target_compile_definitions(dvpf_two_host_test PRIVATE
    DVPF_LEARNER_SERVICE_EXE="${dvpf_learner_service_EXECUTABLE}"
    DVPF_LEARNER_CLIENT_EXE="${dvpf_learner_client_EXECUTABLE}")
  # The learning loop across the two hosts: the ground records (dvpf_bag), the drone tracks.
  if(dvpf_bag_FOUND AND dvpf_estimator_FOUND)
    target_compile_definitions(dvpf_two_host_test PRIVATE
      DVPF_BAG_EXE="${dvpf_bag_EXECUTABLE}"
      DVPF_BELIEF_TRACKER_EXE="${dvpf_belief_tracker_EXECUTABLE}")
  endif()
else()
  message(STATUS "two_host: dvpf_learner not found, the 20-cut drill is skipped")
endif()
