cmake_minimum_required(VERSION 3.16)
project(dvpf_transport LANGUAGES CXX)
include(${CMAKE_CURRENT_LIST_DIR}/../../cmake/DvpfCommon.cmake)

# Vendor-neutral transport: message structs (dvpf::msg), validation, role interfaces,
# request/reply, vendor options and the in-process transport. No DDS dependency.
find_package(Threads REQUIRED)

add_library(dvpf_transport SHARED
  src/validation.cpp src/options.cpp src/service.cpp src/inprocess.cpp src/domain_lease.cpp)
add_library(dvpf_transport::dvpf_transport ALIAS dvpf_transport)
dvpf_project_target(dvpf_transport)
target_include_directories(dvpf_transport PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(dvpf_transport PUBLIC Threads::Threads)
target_compile_features(dvpf_transport PUBLIC cxx_std_20)

# dvpf_domain_lease: runs a command on a leased DDS domain id (scripts: soak, latency evidence).
add_executable(dvpf_domain_lease src/domain_lease_main.cpp)
dvpf_project_target(dvpf_domain_lease)
target_link_libraries(dvpf_domain_lease PRIVATE dvpf_transport)
set_target_properties(dvpf_domain_lease PROPERTIES INSTALL_RPATH "$ORIGIN/../lib")

include(CTest)
if(BUILD_TESTING)
  dvpf_add_gtest(dvpf_transport_test
    SOURCES test/inprocess_test.cpp test/validation_test.cpp test/options_test.cpp
            test/domain_lease_test.cpp
    LIBS dvpf_transport)
  add_test(NAME dvpf_domain_lease_help COMMAND dvpf_domain_lease --help)
  # The command sees its leased id in DVPF_DOMAIN_ID (1..232, never the default 0).
  add_test(NAME dvpf_domain_lease_sets_the_domain
    COMMAND dvpf_domain_lease sh -c "test \"$DVPF_DOMAIN_ID\" -ge 1 && test \"$DVPF_DOMAIN_ID\" -le 232")
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS dvpf_domain_lease RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS dvpf_transport EXPORT dvpf_transportTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT dvpf_transportTargets NAMESPACE dvpf_transport:: DESTINATION share/dvpf_transport/cmake)
configure_package_config_file(cmake/dvpf_transportConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/dvpf_transportConfig.cmake INSTALL_DESTINATION share/dvpf_transport/cmake)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/dvpf_transportConfig.cmake DESTINATION share/dvpf_transport/cmake)
