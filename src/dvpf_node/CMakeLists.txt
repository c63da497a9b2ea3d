cmake_minimum_required(VERSION 3.22)
project(dvpf_node VERSION 0.1.0 LANGUAGES CXX)
find_package(dvpf_cmake REQUIRED)

# What every node executable shares: the common command line (--params, --dds, --domain-id,
# --print-params, --log-level, --help), YAML parameter reading with key-path errors, the
# common parameters, the heartbeat publisher and the stop loop. No node logic.
dvpf_find_package(Threads)
dvpf_find_package(dvpf_io)
dvpf_find_package(dvpf_transport)
dvpf_find_package(yaml-cpp)

dvpf_add_library(dvpf_node SOURCES src/node_support.cpp src/node_clock.cpp
  PUBLIC dvpf_io::dvpf_io dvpf_transport::dvpf_transport yaml-cpp Threads::Threads)

include(CTest)
if(BUILD_TESTING)
  find_package(dvpf_testing REQUIRED)
  dvpf_add_gtest(dvpf_node_test
    SOURCES test/node_support_test.cpp test/node_clock_test.cpp test/log_throttle_test.cpp
    LIBS dvpf_node)
endif()

dvpf_package()
