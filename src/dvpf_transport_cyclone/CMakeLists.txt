cmake_minimum_required(VERSION 3.16)
project(dvpf_transport_cyclone LANGUAGES C CXX)
include(${CMAKE_CURRENT_LIST_DIR}/../../cmake/DvpfCommon.cmake)

# Cyclone DDS backend of dvpf_transport (neutral structs <-> idlc C types).
find_package(dvpf_transport REQUIRED)
find_package(dvpf_idl REQUIRED)
find_package(CycloneDDS REQUIRED)

add_library(dvpf_transport_cyclone SHARED src/participant.cpp src/convert.cpp)
add_library(dvpf_transport_cyclone::dvpf_transport_cyclone ALIAS dvpf_transport_cyclone)
dvpf_project_target(dvpf_transport_cyclone)
# Installed libraries find their dependencies in other colcon install prefixes without
# LD_LIBRARY_PATH.
set_target_properties(dvpf_transport_cyclone PROPERTIES INSTALL_RPATH_USE_LINK_PATH TRUE)
target_include_directories(dvpf_transport_cyclone PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(dvpf_transport_cyclone
  PUBLIC dvpf_transport::dvpf_transport
  PRIVATE dvpf_idl::dvpf_idl_cyclone CycloneDDS::ddsc)

include(CTest)
if(BUILD_TESTING)
  dvpf_add_gtest(dvpf_transport_cyclone_test SOURCES test/cyclone_test.cpp
    LIBS dvpf_transport_cyclone dvpf_idl::dvpf_idl_cyclone CycloneDDS::ddsc)
  target_include_directories(dvpf_transport_cyclone_test PRIVATE src)
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS dvpf_transport_cyclone EXPORT dvpf_transport_cycloneTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT dvpf_transport_cycloneTargets NAMESPACE dvpf_transport_cyclone::
  DESTINATION share/dvpf_transport_cyclone/cmake)
configure_package_config_file(cmake/Config.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/dvpf_transport_cycloneConfig.cmake
  INSTALL_DESTINATION share/dvpf_transport_cyclone/cmake)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/dvpf_transport_cycloneConfig.cmake
  DESTINATION share/dvpf_transport_cyclone/cmake)
