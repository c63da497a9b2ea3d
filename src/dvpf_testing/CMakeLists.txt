cmake_minimum_required(VERSION 3.22)
project(dvpf_testing VERSION 0.1.0 LANGUAGES CXX)
find_package(dvpf_cmake REQUIRED)

# Test support for every package's tests (never linked by product code): temporary folders,
# error assertions, small lattices, synthetic demonstrations, message generators. Header-only
# and below every DVPF package, so that dvpf_core's and dvpf_transport's own tests can use it:
# the headers that name core or message types need the consumer to link dvpf_core or
# dvpf_transport (each header says which).
dvpf_add_library(dvpf_testing INTERFACE)

include(CTest)
if(BUILD_TESTING)
  dvpf_add_gtest(dvpf_testing_test SOURCES test/testing_test.cpp LIBS dvpf_testing)
endif()

dvpf_package()
