# Integration tests of dvpf_vehicle_link over real DDS (test/vehicle_link): the executable as
# a subprocess (Cyclone DDS), Cyclone and Fast DDS on the test side, on leased domain ids.
#
# In the dvpf_integration_tests package (after find_package(dvpf_vehicle_link QUIET) and
# find_package(dvpf_transport_dds REQUIRED)):
#   include(vehicle_link/vehicle_link_tests.cmake)
#   dvpf_vehicle_link_integration_tests()
# From the dvpf_vehicle_link package itself (option DVPF_VEHICLE_LINK_INTEGRATION_TESTS):
#   dvpf_vehicle_link_integration_tests(NODE_EXECUTABLE $<TARGET_FILE:dvpf_vehicle_link>
#                                       LIBS dvpf_transport_dds::dvpf_transport_dds ...)
# Only one of the two should be active in a build (the same test would run twice).
include_guard(GLOBAL)
set(_DVPF_VL_IT_DIR ${CMAKE_CURRENT_LIST_DIR})

function(dvpf_vehicle_link_integration_tests)
  cmake_parse_arguments(ARG "" "NODE_EXECUTABLE" "LIBS" ${ARGN})
  if(NOT ARG_NODE_EXECUTABLE)
    if(NOT dvpf_vehicle_link_FOUND)
      message(STATUS "vehicle_link integration tests skipped: dvpf_vehicle_link not found")
      return()
    endif()
    set(ARG_NODE_EXECUTABLE ${dvpf_vehicle_link_EXECUTABLE})
  endif()
  if(NOT ARG_LIBS)
    set(ARG_LIBS dvpf_transport_dds::dvpf_transport_dds)
  endif()
  dvpf_add_gtest(dvpf_vehicle_link_integration_test
    SOURCES ${_DVPF_VL_IT_DIR}/vehicle_link_integration_test.cpp
    LIBS ${ARG_LIBS})
  target_compile_definitions(dvpf_vehicle_link_integration_test PRIVATE
    DVPF_VEHICLE_LINK_EXE="${ARG_NODE_EXECUTABLE}")
endfunction()
