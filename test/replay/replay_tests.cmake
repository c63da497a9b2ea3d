# Replay as a regression harness (test/replay): a closed-loop flight recorded with dvpf_bag,
# its pose, cmd_vel and transition model played into a fresh belief tracker, whose estimates
# are compared with the recorded ones. Each phase on a leased DDS domain id of its own.
#
#   include(replay/replay_tests.cmake)   # after find_package of the node packages and dvpf_bag
include_guard(GLOBAL)
set(_DVPF_REPLAY_DIR ${CMAKE_CURRENT_LIST_DIR})

if(NOT dvpf_bag_FOUND OR NOT dvpf_vehicle_link_FOUND OR NOT dvpf_estimator_FOUND
   OR NOT dvpf_planner_FOUND OR NOT dvpf_msg_codec_FOUND)
  message(STATUS "replay tests skipped: dvpf_bag, dvpf_vehicle_link, dvpf_estimator, "
                 "dvpf_planner or dvpf_msg_codec not found")
  return()
endif()

dvpf_add_gtest(dvpf_belief_replay_test
  SOURCES ${_DVPF_REPLAY_DIR}/belief_replay_test.cpp
  LIBS dvpf_bag::dvpf_bag dvpf_msg_codec::dvpf_msg_codec dvpf_transport::dvpf_transport
       dvpf_transport_dds::dvpf_transport_dds)
target_compile_definitions(dvpf_belief_replay_test PRIVATE
  DVPF_BAG_EXE="${dvpf_bag_EXECUTABLE}"
  DVPF_VEHICLE_LINK_EXE="${dvpf_vehicle_link_EXECUTABLE}"
  DVPF_BELIEF_TRACKER_EXE="${dvpf_belief_tracker_EXECUTABLE}"
  DVPF_PLANNER_EXE="${dvpf_planner_EXECUTABLE}")
