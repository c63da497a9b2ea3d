cmake_minimum_required(VERSION 3.22)
project(dvpf_transport_cyclone VERSION 0.1.0 LANGUAGES C CXX)
find_package(dvpf_cmake REQUIRED)

# Cyclone DDS backend of dvpf_transport (neutral structs <-> idlc C types).
dvpf_find_package(dvpf_transport)
dvpf_find_package(dvpf_idl)
dvpf_find_package(CycloneDDS)

dvpf_add_library(dvpf_transport_cyclone SOURCES src/participant.cpp src/convert.cpp
  PUBLIC dvpf_transport::dvpf_transport
  PRIVATE dvpf_idl::dvpf_idl_cyclone CycloneDDS::ddsc)

include(CTest)
if(BUILD_TESTING)
  find_package(dvpf_testing REQUIRED)
  dvpf_add_gtest(dvpf_transport_cyclone_test SOURCES test/cyclone_test.cpp
    LIBS dvpf_transport_cyclone dvpf_idl::dvpf_idl_cyclone CycloneDDS::ddsc dvpf_testing::dvpf_testing)
  target_include_directories(dvpf_transport_cyclone_test PRIVATE src)
endif()

# Fuzz target: every IDL type's receive path (libFuzzer with -DDVPF_FUZZ=ON and clang, see
# ./dvpf fuzz; otherwise a replay test of its checked-in inputs).
if(DVPF_FUZZ OR BUILD_TESTING)
  find_package(dvpf_testing REQUIRED)
  dvpf_add_fuzzer(dvpf_fuzz_cyclone_msg CORPUS msg SOURCES fuzz/msg_fuzz.cpp INCLUDES src
    LIBS dvpf_transport_cyclone dvpf_idl::dvpf_idl_cyclone CycloneDDS::ddsc dvpf_testing::dvpf_testing)
endif()

dvpf_package()
