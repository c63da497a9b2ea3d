cmake_minimum_required(VERSION 3.16)
project(dvpf_launch VERSION 0.1.0 LANGUAGES CXX)
include(${CMAKE_CURRENT_LIST_DIR}/../../cmake/DvpfCommon.cmake)

# dvpf_launch: starts and supervises the nodes of a YAML launch file. No DDS dependency.
include(GNUInstallDirs)
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
set(CMAKE_INSTALL_RPATH_USE_LINK_PATH TRUE)
find_package(dvpf_io REQUIRED)
find_package(yaml-cpp REQUIRED)

add_library(dvpf_launch_lib STATIC src/launch_file.cpp src/launcher.cpp)
add_library(dvpf_launch::dvpf_launch_lib ALIAS dvpf_launch_lib)
dvpf_project_target(dvpf_launch_lib)
target_include_directories(dvpf_launch_lib PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(dvpf_launch_lib PUBLIC dvpf_io::dvpf_io PRIVATE yaml-cpp)
target_compile_features(dvpf_launch_lib PUBLIC cxx_std_20)

add_executable(dvpf_launch src/main.cpp)
dvpf_project_target(dvpf_launch)
target_link_libraries(dvpf_launch PRIVATE dvpf_launch_lib dvpf_io::dvpf_io)

include(CTest)
if(BUILD_TESTING)
  dvpf_add_gtest(dvpf_launch_file_test SOURCES test/launch_file_test.cpp LIBS dvpf_launch_lib)
  target_compile_definitions(dvpf_launch_file_test PRIVATE
    DVPF_LAUNCH_REPO_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../..")
  dvpf_add_gtest(dvpf_launch_process_test SOURCES test/launcher_test.cpp LIBS dvpf_launch_lib)
  target_compile_definitions(dvpf_launch_process_test PRIVATE
    DVPF_LAUNCH_EXE="$<TARGET_FILE:dvpf_launch>")
  add_test(NAME dvpf_launch_help COMMAND dvpf_launch --help)
endif()

install(TARGETS dvpf_launch RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES package.xml DESTINATION share/dvpf_launch)
