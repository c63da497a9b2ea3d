# Integration tests of dvpf_vehicle_link over real DDS (test/vehicle_link): the installed
# executable as a subprocess (Cyclone DDS), Cyclone and Fast DDS on the test side, on leased
# domain ids. Included by test/CMakeLists.txt after find_package(dvpf_vehicle_link QUIET).
include_guard(GLOBAL)

if(NOT dvpf_vehicle_link_FOUND)
  message(STATUS "vehicle_link integration tests skipped: dvpf_vehicle_link not found")
  return()
endif()
dvpf_add_gtest(dvpf_vehicle_link_integration_test
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/vehicle_link_integration_test.cpp
  LIBS dvpf_transport_dds::dvpf_transport_dds)
target_compile_definitions(dvpf_vehicle_link_integration_test PRIVATE
  DVPF_VEHICLE_LINK_EXE="${dvpf_vehicle_link_EXECUTABLE}")

# dvpf_operator against the running vehicle link (test/vehicle_link/operator_cli_test.cpp).
dvpf_add_gtest(dvpf_operator_cli_test
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/operator_cli_test.cpp
  LIBS dvpf_transport_dds::dvpf_transport_dds dvpf_transport::dvpf_transport)
target_compile_definitions(dvpf_operator_cli_test PRIVATE
  DVPF_VEHICLE_LINK_EXE="${dvpf_vehicle_link_EXECUTABLE}"
  DVPF_OPERATOR_EXE="${dvpf_operator_EXECUTABLE}")
