# dvpf_topic against a running dvpf_vehicle_link (both installed executables as subprocesses),
# per vendor pairing, on leased domain ids. Included by test/CMakeLists.txt.
include_guard(GLOBAL)

if(NOT dvpf_topic_FOUND OR NOT dvpf_vehicle_link_FOUND)
  message(STATUS "dvpf_topic CLI tests skipped: dvpf_topic or dvpf_vehicle_link not found")
  return()
endif()
dvpf_add_gtest(dvpf_topic_cli_test
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/topic_cli_test.cpp
  LIBS dvpf_transport_dds::dvpf_transport_dds dvpf_transport::dvpf_transport)
target_compile_definitions(dvpf_topic_cli_test PRIVATE
  DVPF_TOPIC_EXE="${dvpf_topic_EXECUTABLE}"
  DVPF_VEHICLE_LINK_EXE="${dvpf_vehicle_link_EXECUTABLE}")
