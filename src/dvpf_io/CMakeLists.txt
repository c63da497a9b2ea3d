cmake_minimum_required(VERSION 3.22)
project(dvpf_io VERSION 0.1.0 LANGUAGES CXX)
find_package(dvpf_cmake REQUIRED)

# dvpf_io owns every file format and the small utilities shared by DVPF executables.
# It is the layer that touches files, clocks and signals so that dvpf_core does not.
dvpf_find_package(dvpf_core)
dvpf_find_package(yaml-cpp)
# JSON (io/json.hpp, header-only): public, the metrics writers and their tests build on it.
dvpf_find_package(nlohmann_json)
# Weighed and not taken (issue 9, measured): CLI11 for args.cpp (it takes "--out" as the value
# of a list option, accepts "--flag=yes", words every error differently, and its help is not
# ours: more code to keep the messages than it removes; 4.7x the compile time of args.cpp);
# spdlog for log.cpp (no rate limiting, "warning" for "[warn]" needs a custom flag formatter,
# 95 lines for today's 60, and two more shared libraries in every executable).

file(GLOB DVPF_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
dvpf_add_library(dvpf_io STATIC SOURCES ${DVPF_IO_SOURCES}
  PUBLIC dvpf_core::dvpf_core nlohmann_json::nlohmann_json PRIVATE yaml-cpp)

include(CTest)
if(BUILD_TESTING)
  find_package(dvpf_testing REQUIRED)
  set(DVPF_IO_TESTS demonstration_csv config section_file model_file policy_file log args stop_signal
    json progress real_flights yaml_reader demo_recorder)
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

# Fuzz targets: CSV, YAML/config, section files (libFuzzer with -DDVPF_FUZZ=ON and clang, see
# ./dvpf fuzz; otherwise replay tests of their checked-in inputs).
if(DVPF_FUZZ OR BUILD_TESTING)
  foreach(f csv yaml section)
    dvpf_add_fuzzer(dvpf_fuzz_${f} CORPUS ${f} SOURCES fuzz/${f}_fuzz.cpp LIBS dvpf_io)
  endforeach()
endif()

dvpf_package()
