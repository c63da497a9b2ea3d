cmake_minimum_required(VERSION 3.22)
project(dvpf_msg_codec VERSION 0.1.0 LANGUAGES CXX)
find_package(dvpf_cmake REQUIRED)

# Message <-> core conversions (dvpf::msg <-> dvpf::core), the PolicyField layout among them.
# Pure functions: no transport calls, no clock, no PCL.
dvpf_find_package(dvpf_core)
dvpf_find_package(dvpf_transport)

dvpf_add_library(dvpf_msg_codec SOURCES src/conversions.cpp src/policy_field_codec.cpp
          src/provenance.cpp
  PUBLIC dvpf_core::dvpf_core dvpf_transport::dvpf_transport)

include(CTest)
if(BUILD_TESTING)
  find_package(dvpf_testing REQUIRED)
  dvpf_add_gtest(dvpf_msg_codec_test
    SOURCES test/conversions_test.cpp test/policy_field_codec_test.cpp test/provenance_test.cpp
    LIBS dvpf_msg_codec dvpf_testing::dvpf_testing)
endif()

dvpf_package()
