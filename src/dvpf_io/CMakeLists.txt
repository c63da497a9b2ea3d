cmake_minimum_required(VERSION 3.22)
project(dvpf_io VERSION 0.1.0 LANGUAGES CXX)
include(${CMAKE_CURRENT_LIST_DIR}/../../cmake/DvpfCommon.cmake)

# dvpf_io owns every file format and the small utilities shared by DVPF executables.
# It is the layer that touches files, clocks and signals so that dvpf_core does not.
find_package(dvpf_core REQUIRED)
find_package(yaml-cpp REQUIRED)

add_library(dvpf_io
  src/io_error.cpp
  src/atomic_file.cpp
  src/demonstration_csv.cpp
  src/config.cpp
  src/section_file.cpp
  src/model_file.cpp
  src/policy_file.cpp
  src/log.cpp
  src/args.cpp
  src/stop_signal.cpp
  src/json_writer.cpp
  src/progress.cpp
  src/yaml_reader.cpp)
add_library(dvpf_io::dvpf_io ALIAS dvpf_io)
dvpf_project_target(dvpf_io)
target_include_directories(dvpf_io PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(dvpf_io PUBLIC dvpf_core::dvpf_core PRIVATE yaml-cpp)

include(GNUInstallDirs)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY config/ DESTINATION share/dvpf_io/config)
install(TARGETS dvpf_io EXPORT dvpf_ioTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(EXPORT dvpf_ioTargets NAMESPACE dvpf_io:: DESTINATION share/dvpf_io/cmake)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/dvpf_ioConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/dvpf_ioConfig.cmake INSTALL_DESTINATION share/dvpf_io/cmake)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/dvpf_ioConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/dvpf_ioConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/dvpf_ioConfigVersion.cmake DESTINATION share/dvpf_io/cmake)
install(FILES package.xml DESTINATION share/dvpf_io)

include(CTest)
if(BUILD_TESTING)
  set(DVPF_IO_TESTS demonstration_csv config section_file model_file policy_file log args stop_signal
    json_writer progress real_flights yaml_reader)
  foreach(t ${DVPF_IO_TESTS})
    dvpf_add_gtest(dvpf_io_${t}_test SOURCES test/${t}_test.cpp LIBS dvpf_io)
    # Paths relative to this source tree (never an absolute machine path in git).
    target_compile_definitions(dvpf_io_${t}_test PRIVATE
      DVPF_IO_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
      DVPF_REAL_FLIGHTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../../shared/data/real_flights")
  endforeach()
  # yaml_reader.hpp includes yaml-cpp (dvpf_io links it privately).
  target_link_libraries(dvpf_io_yaml_reader_test PRIVATE yaml-cpp)
endif()
