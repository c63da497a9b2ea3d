cmake_minimum_required(VERSION 3.16)
project(dvpf_transport_dds LANGUAGES CXX)
include(${CMAKE_CURRENT_LIST_DIR}/../../cmake/DvpfCommon.cmake)

# The run-time vendor factory: links both DDS backends (and the in-process transport) and
# gives nodes dvpf::transport::make_participant(). Also the dvpf_transport_bench executable.
find_package(dvpf_transport REQUIRED)
find_package(dvpf_transport_cyclone REQUIRED)
find_package(dvpf_transport_fastdds REQUIRED)

add_library(dvpf_transport_dds SHARED src/factory.cpp)
add_library(dvpf_transport_dds::dvpf_transport_dds ALIAS dvpf_transport_dds)
dvpf_project_target(dvpf_transport_dds)
# Installed libraries find their dependencies in other colcon install prefixes without
# LD_LIBRARY_PATH.
set_target_properties(dvpf_transport_dds PROPERTIES INSTALL_RPATH_USE_LINK_PATH TRUE)
target_include_directories(dvpf_transport_dds PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(dvpf_transport_dds
  PUBLIC dvpf_transport::dvpf_transport
  PRIVATE dvpf_transport_cyclone::dvpf_transport_cyclone
          dvpf_transport_fastdds::dvpf_transport_fastdds)

add_executable(dvpf_transport_bench src/bench.cpp)
dvpf_project_target(dvpf_transport_bench)
target_link_libraries(dvpf_transport_bench PRIVATE dvpf_transport_dds)
set_target_properties(dvpf_transport_bench PROPERTIES INSTALL_RPATH "$ORIGIN/../lib"
  INSTALL_RPATH_USE_LINK_PATH TRUE)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS dvpf_transport_dds EXPORT dvpf_transport_ddsTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS dvpf_transport_bench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT dvpf_transport_ddsTargets NAMESPACE dvpf_transport_dds::
  DESTINATION share/dvpf_transport_dds/cmake)
configure_package_config_file(cmake/Config.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/dvpf_transport_ddsConfig.cmake
  INSTALL_DESTINATION share/dvpf_transport_dds/cmake)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/dvpf_transport_ddsConfig.cmake
  DESTINATION share/dvpf_transport_dds/cmake)
