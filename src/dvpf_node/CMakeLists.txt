cmake_minimum_required(VERSION 3.16)
project(dvpf_node VERSION 0.1.0 LANGUAGES CXX)
include(${CMAKE_CURRENT_LIST_DIR}/../../cmake/DvpfCommon.cmake)

# What every node executable shares: the common command line (--params, --dds, --domain-id,
# --print-params, --log-level, --help), YAML parameter reading with key-path errors, the
# common parameters, the heartbeat publisher and the stop loop. No node logic.
include(GNUInstallDirs)
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
set(CMAKE_INSTALL_RPATH_USE_LINK_PATH TRUE)
find_package(Threads REQUIRED)
find_package(dvpf_io REQUIRED)
find_package(dvpf_transport REQUIRED)
find_package(yaml-cpp REQUIRED)

add_library(dvpf_node SHARED src/node_support.cpp)
add_library(dvpf_node::dvpf_node ALIAS dvpf_node)
dvpf_project_target(dvpf_node)
target_include_directories(dvpf_node PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(dvpf_node PUBLIC dvpf_io::dvpf_io dvpf_transport::dvpf_transport yaml-cpp
  Threads::Threads)

include(CTest)
if(BUILD_TESTING)
  dvpf_add_gtest(dvpf_node_test SOURCES test/node_support_test.cpp LIBS dvpf_node)
endif()

include(CMakePackageConfigHelpers)
install(TARGETS dvpf_node EXPORT dvpf_nodeTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT dvpf_nodeTargets NAMESPACE dvpf_node:: DESTINATION share/dvpf_node/cmake)
configure_package_config_file(cmake/dvpf_nodeConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/dvpf_nodeConfig.cmake INSTALL_DESTINATION share/dvpf_node/cmake)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/dvpf_nodeConfig.cmake DESTINATION share/dvpf_node/cmake)
install(FILES package.xml DESTINATION share/dvpf_node)
