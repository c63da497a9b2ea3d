cmake_minimum_required(VERSION 3.22)
project(dvpf_integration_tests LANGUAGES CXX)
find_package(dvpf_cmake REQUIRED)

# Integration tests of the DVPF system. Each test binary lives in its own folder; later
# closed-loop tests add folders and find_package() what they need here.
#
# Domain ids: every test leases its own (dvpf::transport::DomainLease, see
# docs/ARCHITECTURE.md "DDS domain ids of the tests"); no fixed ids.
find_package(dvpf_transport REQUIRED)
find_package(dvpf_transport_dds REQUIRED)
find_package(dvpf_testing REQUIRED)
# Every integration test uses the test support (node processes, waits, message generators).
link_libraries(dvpf_testing::dvpf_testing)

include(CTest)
if(BUILD_TESTING)
  dvpf_add_gtest(dvpf_cross_vendor_test
    SOURCES cross_vendor/cross_vendor_test.cpp
    LIBS dvpf_transport_dds::dvpf_transport_dds dvpf_transport::dvpf_transport)
  # Raw samples and discovery across vendors.
  dvpf_add_gtest(dvpf_raw_transport_test
    SOURCES cross_vendor/raw_test.cpp
    LIBS dvpf_transport_dds::dvpf_transport_dds dvpf_transport::dvpf_transport)
  find_package(dvpf_vehicle_link QUIET)
  # Vehicle link node over DDS.
  if(dvpf_vehicle_link_FOUND)
    include(vehicle_link/vehicle_link_tests.cmake)
  endif()
  # dvpf_topic subcommands against a running vehicle link: topic/.
  find_package(dvpf_topic QUIET)
  include(topic/topic_tests.cmake)
  # Closed loop (vehicle link + belief tracker + planner processes): closed_loop/.
  find_package(dvpf_estimator QUIET)
  find_package(dvpf_planner QUIET)
  find_package(dvpf_learner QUIET)
  find_package(dvpf_latency QUIET)
  include(closed_loop/closed_loop_tests.cmake)
  # Replay of a recorded closed loop into a fresh belief tracker (dvpf_bag): replay/.
  find_package(dvpf_bag QUIET)
  find_package(dvpf_msg_codec QUIET)
  include(replay/replay_tests.cmake)
  # Two hosts (network namespaces) with a deployment file: two_host/.
  find_package(dvpf_launch QUIET)
  include(two_host/two_host_tests.cmake)
  # The shipped role files (launch/drone.yaml, ground_station.yaml) on one host: they start,
  # record, monitor and stop cleanly (test/launch/role_files_test.sh).
  if(dvpf_launch_FOUND AND dvpf_bag_FOUND AND dvpf_topic_FOUND AND dvpf_planner_FOUND
     AND dvpf_estimator_FOUND AND dvpf_learner_FOUND AND dvpf_vehicle_link_FOUND)
    set(_role_path "")
    foreach(_exe dvpf_launch dvpf_domain_lease dvpf_topic)
      get_filename_component(_d ${${_exe}_EXECUTABLE} DIRECTORY)
      string(APPEND _role_path "${_d}:")
    endforeach()
    add_test(NAME dvpf_role_files_test
      COMMAND /usr/bin/env "PATH=${_role_path}/usr/bin:/bin" dvpf_domain_lease --
              /bin/bash ${CMAKE_CURRENT_SOURCE_DIR}/launch/role_files_test.sh
              ${CMAKE_CURRENT_SOURCE_DIR}/../launch)
    set_tests_properties(dvpf_role_files_test PROPERTIES TIMEOUT 180)
  endif()
  # The docker runtime stage's promise, on this install (docker/Dockerfile): every installed
  # ELF file resolves its libraries with an empty environment, every library it links comes
  # from a package in docker/runtime-packages.txt, every executable answers --help.
  add_test(NAME dvpf_runtime_stage_is_complete
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/../scripts/check_runtime_stage.py
            ${CMAKE_INSTALL_PREFIX}/.. ${CMAKE_CURRENT_SOURCE_DIR}/../docker/runtime-packages.txt)
  set_tests_properties(dvpf_runtime_stage_is_complete PROPERTIES TIMEOUT 300)
  # Malformed samples on every node input (both vendors on the rogue side): malformed/.
  include(malformed/malformed_tests.cmake)
  # The 2-minute soak of the full closed loop (scripts/soak.sh --check): soak/.
  find_package(dvpf_sim QUIET)
  include(soak/soak_tests.cmake)
  # ./dvpf demo --quick end to end, its report in headless Chromium: demo/.
  find_package(dvpf_launch QUIET)
  find_package(dvpf_sim QUIET)
  include(demo/demo_tests.cmake)
endif()
