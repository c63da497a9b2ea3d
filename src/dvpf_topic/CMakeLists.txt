cmake_minimum_required(VERSION 3.22)
project(dvpf_topic VERSION 0.1.0 LANGUAGES CXX)
find_package(dvpf_cmake REQUIRED)

# dvpf_topic: list / echo / hz / bw / info / pub on the DVPF DDS domain (either vendor), over
# the transport's raw samples and discovery (dvpf/transport/raw.hpp). The CLI test against a
# running vehicle link lives with the integration tests (test/topic).
dvpf_find_package(dvpf_transport)
dvpf_find_package(dvpf_transport_dds)
dvpf_find_package(dvpf_io)
dvpf_find_package(dvpf_node)
dvpf_find_package(yaml-cpp)

# The sample formatter (header-only): CDR bytes -> YAML/flat text, rates and bandwidth; the
# system monitor's logic (monitor.hpp).
dvpf_add_library(dvpf_topic_format INTERFACE EXPORT_NAME format
  PUBLIC dvpf_transport::dvpf_transport yaml-cpp)

# DT_RPATH: the vendor backends behind dvpf_transport_dds resolve through the executable.
dvpf_add_executable(dvpf_topic SOURCES src/main.cpp DT_RPATH
  LIBS dvpf_topic_format dvpf_transport_dds::dvpf_transport_dds dvpf_io::dvpf_io
       dvpf_node::dvpf_node)

include(CTest)
if(BUILD_TESTING)
  find_package(dvpf_testing REQUIRED)
  dvpf_add_gtest(dvpf_topic_format_test SOURCES test/format_test.cpp
    LIBS dvpf_topic_format dvpf_testing::dvpf_testing)
  dvpf_add_gtest(dvpf_topic_monitor_test SOURCES test/monitor_test.cpp
    LIBS dvpf_topic_format dvpf_testing::dvpf_testing)
  add_test(NAME dvpf_topic_help COMMAND dvpf_topic --help)
  add_test(NAME dvpf_topic_monitor_help COMMAND dvpf_topic monitor --help)
  add_test(NAME dvpf_topic_echo_help COMMAND dvpf_topic echo --help)
endif()

dvpf_package()
