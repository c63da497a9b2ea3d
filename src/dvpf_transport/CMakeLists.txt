cmake_minimum_required(VERSION 3.22)
project(dvpf_transport VERSION 0.1.0 LANGUAGES CXX)
find_package(dvpf_cmake REQUIRED)

# Vendor-neutral transport: message structs (dvpf::msg), validation, role interfaces,
# request/reply, vendor options, the in-process transport and the DDS domain leases of tests.
# No DDS dependency.
dvpf_find_package(Threads)

dvpf_add_library(dvpf_transport
  SOURCES src/validation.cpp src/options.cpp src/service.cpp src/inprocess.cpp
          src/domain_lease.cpp
  PUBLIC Threads::Threads)

# dvpf_domain_lease: runs a command on a leased DDS domain id (scripts: soak, latency evidence).
dvpf_add_executable(dvpf_domain_lease SOURCES src/domain_lease_main.cpp LIBS dvpf_transport)

include(CTest)
if(BUILD_TESTING)
  find_package(dvpf_testing REQUIRED)
  dvpf_add_gtest(dvpf_transport_test
    SOURCES test/inprocess_test.cpp test/validation_test.cpp test/options_test.cpp
            test/domain_lease_test.cpp test/cdr_test.cpp
    LIBS dvpf_transport dvpf_testing::dvpf_testing)
  add_test(NAME dvpf_domain_lease_help COMMAND dvpf_domain_lease --help)
  # The command sees its leased id in DVPF_DOMAIN_ID (1..232, never the default 0).
  add_test(NAME dvpf_domain_lease_sets_the_domain
    COMMAND dvpf_domain_lease sh -c "test \"$DVPF_DOMAIN_ID\" -ge 1 && test \"$DVPF_DOMAIN_ID\" -le 232")
endif()

dvpf_package()
