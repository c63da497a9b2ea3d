cmake_minimum_required(VERSION 3.16)
project(dvpf_topic VERSION 0.1.0 LANGUAGES CXX)
include(${CMAKE_CURRENT_LIST_DIR}/../../cmake/DvpfCommon.cmake)

# dvpf_topic: list / echo / hz / bw / info / pub on the DVPF DDS domain (either vendor), over
# the transport's raw samples and discovery (dvpf/transport/raw.hpp).
include(GNUInstallDirs)
find_package(dvpf_transport REQUIRED)
find_package(dvpf_transport_dds REQUIRED)
find_package(dvpf_io REQUIRED)
find_package(dvpf_node REQUIRED)
find_package(yaml-cpp REQUIRED)

add_library(dvpf_topic_format INTERFACE)
target_include_directories(dvpf_topic_format INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(dvpf_topic_format INTERFACE dvpf_transport::dvpf_transport yaml-cpp)

add_executable(dvpf_topic src/main.cpp)
dvpf_project_target(dvpf_topic)
target_link_libraries(dvpf_topic PRIVATE dvpf_topic_format dvpf_transport_dds::dvpf_transport_dds
  dvpf_io::dvpf_io dvpf_node::dvpf_node)
# DT_RPATH so the vendor backends behind dvpf_transport_dds resolve without LD_LIBRARY_PATH.
target_link_options(dvpf_topic PRIVATE -Wl,--disable-new-dtags)
set_target_properties(dvpf_topic PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}"
  INSTALL_RPATH_USE_LINK_PATH TRUE)

include(CTest)
if(BUILD_TESTING)
  dvpf_add_gtest(dvpf_topic_format_test SOURCES test/format_test.cpp LIBS dvpf_topic_format)
  add_test(NAME dvpf_topic_help COMMAND dvpf_topic --help)
  add_test(NAME dvpf_topic_echo_help COMMAND dvpf_topic echo --help)
  # Every subcommand against a running vehicle link, per vendor (leased domains).
  find_package(dvpf_vehicle_link QUIET)
  if(dvpf_vehicle_link_FOUND)
    dvpf_add_gtest(dvpf_topic_cli_test SOURCES test/topic_cli_test.cpp
      LIBS dvpf_transport_dds::dvpf_transport_dds dvpf_transport::dvpf_transport)
    target_include_directories(dvpf_topic_cli_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../../test/common)
    target_compile_definitions(dvpf_topic_cli_test PRIVATE
      DVPF_TOPIC_EXE="$<TARGET_FILE:dvpf_topic>"
      DVPF_VEHICLE_LINK_EXE="${dvpf_vehicle_link_EXECUTABLE}")
  else()
    message(STATUS "dvpf_topic: dvpf_vehicle_link not found, the CLI test is skipped")
  endif()
endif()

install(TARGETS dvpf_topic RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY config/ DESTINATION share/dvpf_topic/config)
install(FILES package.xml DESTINATION share/dvpf_topic)
