cmake_minimum_required(VERSION 3.22)
project(dvpf_launch VERSION 0.1.0 LANGUAGES CXX)
find_package(dvpf_cmake REQUIRED)

# dvpf_launch: starts and supervises the nodes of a YAML launch file. No DDS dependency.
dvpf_find_package(dvpf_io)
dvpf_find_package(yaml-cpp)

dvpf_add_library(dvpf_launch_lib STATIC NO_INSTALL
  SOURCES src/launch_file.cpp src/launcher.cpp src/deployment.cpp
  PUBLIC dvpf_io::dvpf_io PRIVATE yaml-cpp)
dvpf_add_executable(dvpf_launch SOURCES src/main.cpp LIBS dvpf_launch_lib dvpf_io::dvpf_io)
# dvpf_keystore (openssl): the DDS Security files for dvpf_launch --security; beside dvpf_launch.
install(PROGRAMS scripts/dvpf_keystore DESTINATION ${CMAKE_INSTALL_BINDIR})

include(CTest)
if(BUILD_TESTING)
  find_package(dvpf_testing REQUIRED)
  dvpf_add_gtest(dvpf_launch_file_test SOURCES test/launch_file_test.cpp test/deployment_test.cpp
    LIBS dvpf_launch_lib dvpf_testing::dvpf_testing)
  target_compile_definitions(dvpf_launch_file_test PRIVATE
    DVPF_LAUNCH_REPO_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../..")
  dvpf_add_gtest(dvpf_launch_process_test SOURCES test/launcher_test.cpp
    LIBS dvpf_launch_lib dvpf_testing::dvpf_testing)
  target_compile_definitions(dvpf_launch_process_test PRIVATE
    DVPF_LAUNCH_EXE="$<TARGET_FILE:dvpf_launch>")
  add_test(NAME dvpf_launch_help COMMAND dvpf_launch --help)
  add_test(NAME dvpf_keystore_help COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scripts/dvpf_keystore --help)
endif()

# Fuzz target: the launch-file parser (libFuzzer with -DDVPF_FUZZ=ON and clang, see ./dvpf
# fuzz; otherwise a replay test of its checked-in inputs).
if(DVPF_FUZZ OR BUILD_TESTING)
  dvpf_add_fuzzer(dvpf_fuzz_launch CORPUS launch SOURCES fuzz/launch_fuzz.cpp LIBS dvpf_launch_lib)
endif()

dvpf_package()
