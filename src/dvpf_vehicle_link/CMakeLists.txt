cmake_minimum_required(VERSION 3.16)
project(dvpf_vehicle_link VERSION 0.1.0 LANGUAGES CXX)
include(${CMAKE_CURRENT_LIST_DIR}/../../cmake/DvpfCommon.cmake)

# The vehicle link: command watchdog (pure logic), the vehicle backend interface with the
# simulator backend, the node (transport) and its executable.
include(GNUInstallDirs)
# Installed executables run without sourcing setup.bash (own lib folder + dependencies).
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
set(CMAKE_INSTALL_RPATH_USE_LINK_PATH TRUE)
find_package(Threads REQUIRED)
find_package(dvpf_transport REQUIRED)
find_package(dvpf_sim REQUIRED)
find_package(dvpf_io REQUIRED)
find_package(yaml-cpp REQUIRED)
# The run-time vendor factory (Cyclone DDS, Fast DDS, in-process).
find_package(dvpf_transport_dds REQUIRED)

# Pure logic: the command watchdog / failsafe. No middleware, no clock.
add_library(dvpf_vehicle_link_logic SHARED src/command_watchdog.cpp)
add_library(dvpf_vehicle_link::logic ALIAS dvpf_vehicle_link_logic)
set_target_properties(dvpf_vehicle_link_logic PROPERTIES EXPORT_NAME logic)
dvpf_project_target(dvpf_vehicle_link_logic)
target_include_directories(dvpf_vehicle_link_logic PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_compile_features(dvpf_vehicle_link_logic PUBLIC cxx_std_20)

# Vehicle backend interface + simulator backend. No middleware.
add_library(dvpf_vehicle_link_backend SHARED src/sim_backend.cpp)
add_library(dvpf_vehicle_link::backend ALIAS dvpf_vehicle_link_backend)
set_target_properties(dvpf_vehicle_link_backend PROPERTIES EXPORT_NAME backend)
dvpf_project_target(dvpf_vehicle_link_backend)
target_link_libraries(dvpf_vehicle_link_backend PUBLIC dvpf_vehicle_link_logic dvpf_sim::dvpf_sim)

# The node: params, transport, watchdog and backend together.
add_library(dvpf_vehicle_link_node SHARED
  src/params.cpp src/vehicle_link_node.cpp)
add_library(dvpf_vehicle_link::node ALIAS dvpf_vehicle_link_node)
set_target_properties(dvpf_vehicle_link_node PROPERTIES EXPORT_NAME node)
dvpf_project_target(dvpf_vehicle_link_node)
target_link_libraries(dvpf_vehicle_link_node
  PUBLIC dvpf_vehicle_link_backend dvpf_transport::dvpf_transport
         Threads::Threads
  PRIVATE dvpf_io::dvpf_io yaml-cpp)

add_executable(dvpf_vehicle_link src/main.cpp)
dvpf_project_target(dvpf_vehicle_link)
target_link_libraries(dvpf_vehicle_link PRIVATE dvpf_vehicle_link_node dvpf_io::dvpf_io
  dvpf_transport_dds::dvpf_transport_dds)
# DT_RPATH (not RUNPATH) so that the libraries' own dependencies (e.g. the vendor backends
# behind dvpf_transport_dds, installed without an RPATH) resolve without LD_LIBRARY_PATH.
target_link_options(dvpf_vehicle_link PRIVATE -Wl,--disable-new-dtags)

include(CTest)
if(BUILD_TESTING)
  dvpf_add_gtest(dvpf_vehicle_link_watchdog_test SOURCES test/command_watchdog_test.cpp
    LIBS dvpf_vehicle_link_logic)
  dvpf_add_gtest(dvpf_vehicle_link_backend_test SOURCES test/sim_backend_test.cpp
    LIBS dvpf_vehicle_link_backend)
  dvpf_add_gtest(dvpf_vehicle_link_node_test
    SOURCES test/params_test.cpp test/vehicle_link_node_test.cpp
    LIBS dvpf_vehicle_link_node)
  target_compile_definitions(dvpf_vehicle_link_node_test PRIVATE
    DVPF_VEHICLE_LINK_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  add_test(NAME dvpf_vehicle_link_help COMMAND dvpf_vehicle_link --help)
  add_test(NAME dvpf_vehicle_link_default_params
    COMMAND dvpf_vehicle_link --params ${CMAKE_CURRENT_SOURCE_DIR}/config/vehicle_link.yaml
            --print-params)
  # Integration test over real DDS (test/vehicle_link in the workspace's test/ folder). Off by
  # default: the dvpf_integration_tests package runs it (it would run twice).
  option(DVPF_VEHICLE_LINK_INTEGRATION_TESTS "Build test/vehicle_link from this package (the workspace builds it in test/)" OFF)
  set(_vl_it ${CMAKE_CURRENT_SOURCE_DIR}/../../test/vehicle_link/vehicle_link_tests.cmake)
  if(DVPF_VEHICLE_LINK_INTEGRATION_TESTS AND EXISTS ${_vl_it})
    include(${_vl_it})
    dvpf_vehicle_link_integration_tests(NODE_EXECUTABLE $<TARGET_FILE:dvpf_vehicle_link>
      LIBS dvpf_transport_dds::dvpf_transport_dds)
  endif()
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS dvpf_vehicle_link_logic dvpf_vehicle_link_backend
                dvpf_vehicle_link_node
  EXPORT dvpf_vehicle_linkTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS dvpf_vehicle_link RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY config/ DESTINATION share/dvpf_vehicle_link/config)
install(EXPORT dvpf_vehicle_linkTargets NAMESPACE dvpf_vehicle_link::
  DESTINATION share/dvpf_vehicle_link/cmake)
configure_package_config_file(cmake/dvpf_vehicle_linkConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/dvpf_vehicle_linkConfig.cmake
  INSTALL_DESTINATION share/dvpf_vehicle_link/cmake)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/dvpf_vehicle_linkConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/dvpf_vehicle_linkConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/dvpf_vehicle_linkConfigVersion.cmake
  DESTINATION share/dvpf_vehicle_link/cmake)
install(FILES package.xml DESTINATION share/dvpf_vehicle_link)
