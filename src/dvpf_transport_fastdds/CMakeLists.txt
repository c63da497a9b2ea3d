cmake_minimum_required(VERSION 3.16)
project(dvpf_transport_fastdds LANGUAGES C CXX)
include(${CMAKE_CURRENT_LIST_DIR}/../../cmake/DvpfCommon.cmake)

# Fast DDS backend of dvpf_transport (neutral structs <-> fastddsgen classes).
find_package(dvpf_transport REQUIRED)
find_package(dvpf_idl REQUIRED)
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)

add_library(dvpf_transport_fastdds SHARED src/participant.cpp src/convert.cpp)
add_library(dvpf_transport_fastdds::dvpf_transport_fastdds ALIAS dvpf_transport_fastdds)
dvpf_project_target(dvpf_transport_fastdds)
# Installed libraries find their dependencies in other colcon install prefixes without
# LD_LIBRARY_PATH.
set_target_properties(dvpf_transport_fastdds PROPERTIES INSTALL_RPATH_USE_LINK_PATH TRUE)
target_include_directories(dvpf_transport_fastdds PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(dvpf_transport_fastdds
  PUBLIC dvpf_transport::dvpf_transport
  PRIVATE dvpf_idl::dvpf_idl_fastdds fastrtps fastcdr)

include(CTest)
if(BUILD_TESTING)
  dvpf_add_gtest(dvpf_transport_fastdds_test SOURCES test/fastdds_test.cpp
    LIBS dvpf_transport_fastdds dvpf_idl::dvpf_idl_fastdds fastrtps fastcdr)
  target_include_directories(dvpf_transport_fastdds_test PRIVATE src)
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS dvpf_transport_fastdds EXPORT dvpf_transport_fastddsTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT dvpf_transport_fastddsTargets NAMESPACE dvpf_transport_fastdds::
  DESTINATION share/dvpf_transport_fastdds/cmake)
configure_package_config_file(cmake/Config.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/dvpf_transport_fastddsConfig.cmake
  INSTALL_DESTINATION share/dvpf_transport_fastdds/cmake)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/dvpf_transport_fastddsConfig.cmake
  DESTINATION share/dvpf_transport_fastdds/cmake)
