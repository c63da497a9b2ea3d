# Integration tests of dvpf_vehicle_link over real DDS (test/vehicle_link).
#
#   include(vehicle_link/vehicle_link_tests.cmake)
#   dvpf_vehicle_link_integration_tests(NODE_EXECUTABLE <path or $<TARGET_FILE:...>>
#                                       LIBS dvpf_vehicle_link::topics
#                                            dvpf_transport_dds::dvpf_transport_dds)
#
# Domain ids taken: 41 (Cyclone node, Cyclone test side), 42 (Cyclone node, Fast DDS side).
include_guard(GLOBAL)
set(_DVPF_VL_IT_DIR ${CMAKE_CURRENT_LIST_DIR})

function(dvpf_vehicle_link_integration_tests)
  cmake_parse_arguments(ARG "" "NODE_EXECUTABLE" "LIBS" ${ARGN})
  dvpf_add_gtest(dvpf_vehicle_link_integration_test
    SOURCES ${_DVPF_VL_IT_DIR}/vehicle_link_integration_test.cpp
    LIBS ${ARG_LIBS})
  target_compile_definitions(dvpf_vehicle_link_integration_test PRIVATE
    DVPF_VEHICLE_LINK_EXE="${ARG_NODE_EXECUTABLE}")
endfunction()
