cmake_minimum_required(VERSION 3.22)
project(dvpf_latency VERSION 0.1.0 LANGUAGES CXX)
find_package(dvpf_cmake REQUIRED)

# The pose -> velocity-command latency probe of a running system: dvpf_command_latency, its
# pure bookkeeping (LatencyMatcher, percentile summary) and scripts/latency_evidence.sh.
dvpf_find_package(dvpf_io)
dvpf_find_package(dvpf_node)
dvpf_find_package(dvpf_transport)
dvpf_find_package(dvpf_transport_dds)

dvpf_add_library(dvpf_latency SOURCES src/latency.cpp)
dvpf_add_executable(dvpf_command_latency SOURCES src/latency_main.cpp
  LIBS dvpf_latency dvpf_node::dvpf_node dvpf_io::dvpf_io dvpf_transport_dds::dvpf_transport_dds)

include(CTest)
if(BUILD_TESTING)
  dvpf_add_gtest(dvpf_latency_test SOURCES test/latency_test.cpp LIBS dvpf_latency)
  add_test(NAME dvpf_command_latency_help COMMAND dvpf_command_latency --help)
endif()

dvpf_package()
