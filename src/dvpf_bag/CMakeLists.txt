cmake_minimum_required(VERSION 3.22)
project(dvpf_bag VERSION 0.1.0 LANGUAGES CXX)
find_package(dvpf_cmake REQUIRED)

# dvpf_bag: record / info / play / reindex / export of DDS traffic in rosbag2's sqlite3 layout
# (Humble: metadata.yaml version 5, schema version 3, plus Iron's message_definitions table),
# over the transport's raw samples and discovery (dvpf/transport/raw.hpp). See README.md.
dvpf_find_package(dvpf_transport)
dvpf_find_package(dvpf_transport_dds)
dvpf_find_package(dvpf_io)
dvpf_find_package(dvpf_node)
dvpf_find_package(dvpf_idl)
dvpf_find_package(yaml-cpp)
dvpf_find_package(SQLite3 PRIVATE)   # behind the shared library only

# The IDL text of every message, embedded at build time from dvpf_idl's installed IDL
# (share/dvpf_idl/idl), so that each bag carries the definitions of its types.
get_filename_component(DVPF_BAG_IDL_DIR "${dvpf_idl_DIR}/../idl" ABSOLUTE)
file(GLOB DVPF_BAG_IDL_FILES CONFIGURE_DEPENDS "${DVPF_BAG_IDL_DIR}/*.idl")
if(NOT DVPF_BAG_IDL_FILES)
  message(FATAL_ERROR "dvpf_bag: no IDL files in ${DVPF_BAG_IDL_DIR} (dvpf_idl installed?)")
endif()
set(DVPF_BAG_IDL_CPP ${CMAKE_CURRENT_BINARY_DIR}/generated/idl_sources.cpp)
add_custom_command(
  OUTPUT ${DVPF_BAG_IDL_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUT=${DVPF_BAG_IDL_CPP} "-DFILES=${DVPF_BAG_IDL_FILES}"
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_idl.cmake
  DEPENDS ${DVPF_BAG_IDL_FILES} ${PROJECT_SOURCE_DIR}/cmake/embed_idl.cmake
  COMMENT "dvpf_bag: embedding the DVPF IDL"
  VERBATIM)

dvpf_add_library(dvpf_bag SOURCES
    src/sqlite.cpp src/sha256.cpp src/type_registry.cpp src/metadata.cpp src/bag_writer.cpp
    src/bag_reader.cpp src/recorder.cpp src/player.cpp src/export_csv.cpp ${DVPF_BAG_IDL_CPP}
  PUBLIC dvpf_transport::dvpf_transport dvpf_io::dvpf_io yaml-cpp PRIVATE SQLite::SQLite3)
target_include_directories(dvpf_bag PRIVATE ${PROJECT_SOURCE_DIR}/src)

# DT_RPATH: the vendor backends behind dvpf_transport_dds resolve through the executable.
dvpf_add_executable(dvpf_bag_cli SOURCES src/main.cpp OUTPUT_NAME dvpf_bag DT_RPATH
  LIBS dvpf_bag dvpf_transport_dds::dvpf_transport_dds dvpf_io::dvpf_io dvpf_node::dvpf_node)
# The version a bag's metadata names as its recorder (custom_data dvpf.recorded_by).
target_compile_definitions(dvpf_bag_cli PRIVATE DVPF_BAG_VERSION="${PROJECT_VERSION}")
# The record-rate benchmark (a CLI, not a test): see README.md "Measured".
dvpf_add_executable(dvpf_bag_bench SOURCES bench/record_bench.cpp DT_RPATH
  LIBS dvpf_bag dvpf_transport_dds::dvpf_transport_dds dvpf_io::dvpf_io dvpf_node::dvpf_node)

include(CTest)
# The bag reader's libFuzzer target (./dvpf fuzz bag with -DDVPF_FUZZ=ON; otherwise a replay test
# of its checked-in inputs).
if(DVPF_FUZZ OR BUILD_TESTING)
  find_package(dvpf_testing REQUIRED)
  dvpf_add_fuzzer(dvpf_fuzz_bag CORPUS bag SOURCES fuzz/bag_fuzz.cpp
    LIBS dvpf_bag dvpf_testing::dvpf_testing)
endif()
if(BUILD_TESTING)
  find_program(DVPF_SYSTEM_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
  dvpf_add_gtest(dvpf_bag_storage_test SOURCES test/storage_test.cpp
    LIBS dvpf_bag dvpf_io::dvpf_io SQLite::SQLite3 dvpf_testing::dvpf_testing)
  target_compile_definitions(dvpf_bag_storage_test PRIVATE
    DVPF_PYTHON="${DVPF_SYSTEM_PYTHON}" DVPF_CHECK_SCRIPT="${PROJECT_SOURCE_DIR}/test/check_rosbag2_layout.py")
  dvpf_add_gtest(dvpf_bag_dds_test SOURCES test/record_play_test.cpp
    LIBS dvpf_bag dvpf_transport_dds::dvpf_transport_dds dvpf_node::dvpf_node SQLite::SQLite3
      dvpf_testing::dvpf_testing)
  target_compile_definitions(dvpf_bag_dds_test PRIVATE
    DVPF_BAG_EXE="$<TARGET_FILE:dvpf_bag_cli>"
    DVPF_PYTHON="${DVPF_SYSTEM_PYTHON}" DVPF_CHECK_SCRIPT="${PROJECT_SOURCE_DIR}/test/check_rosbag2_layout.py")
  add_test(NAME dvpf_bag_help COMMAND dvpf_bag_cli --help)
  add_test(NAME dvpf_bag_record_help COMMAND dvpf_bag_cli record --help)
  add_test(NAME dvpf_bag_play_help COMMAND dvpf_bag_cli play --help)
  add_test(NAME dvpf_bag_bench_help COMMAND dvpf_bag_bench --help)
endif()

dvpf_package()
