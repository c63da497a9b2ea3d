cmake_minimum_required(VERSION 3.22)
project(dvpf_idl VERSION 0.1.0 LANGUAGES C CXX)
find_package(dvpf_cmake REQUIRED)

# DVPF message IDL, generated at build time for both DDS vendors:
#   dvpf_idl::dvpf_idl_cyclone  C types from idlc      (#include <dvpf_idl/cyclone/Vehicle.h>)
#   dvpf_idl::dvpf_idl_fastdds  C++ types from fastddsgen (#include <dvpf_idl/fastdds/Vehicle.h>)
# Generated code is not built with the project warning flags.

dvpf_find_package(CycloneDDS)
dvpf_find_package(fastcdr)
dvpf_find_package(fastrtps)

set(DVPF_IDL_NAMES Common Vehicle Perception Planning Learner)
set(DVPF_IDL_DIR ${CMAKE_CURRENT_SOURCE_DIR}/idl)
set(DVPF_IDL_FILES "")
foreach(n ${DVPF_IDL_NAMES})
  list(APPEND DVPF_IDL_FILES ${DVPF_IDL_DIR}/${n}.idl)
endforeach()
set(DVPF_GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/gen)

# --- Cyclone DDS (idlc_generate writes into its CMAKE_CURRENT_BINARY_DIR, so the generating
# subdirectory gets gen/dvpf_idl/cyclone as binary dir to give the headers their prefix).
add_subdirectory(cyclone ${DVPF_GEN_DIR}/dvpf_idl/cyclone)

# --- Fast DDS
set(DVPF_FASTDDS_OUT ${DVPF_GEN_DIR}/dvpf_idl/fastdds)
set(DVPF_FASTDDS_SOURCES "")
set(DVPF_FASTDDS_HEADERS "")
foreach(n ${DVPF_IDL_NAMES})
  list(APPEND DVPF_FASTDDS_SOURCES ${DVPF_FASTDDS_OUT}/${n}.cxx ${DVPF_FASTDDS_OUT}/${n}PubSubTypes.cxx)
  list(APPEND DVPF_FASTDDS_HEADERS ${DVPF_FASTDDS_OUT}/${n}.h ${DVPF_FASTDDS_OUT}/${n}PubSubTypes.h)
endforeach()
find_program(FASTDDSGEN_EXECUTABLE fastddsgen REQUIRED)
add_custom_command(
  OUTPUT ${DVPF_FASTDDS_SOURCES} ${DVPF_FASTDDS_HEADERS}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${DVPF_FASTDDS_OUT}
  COMMAND ${FASTDDSGEN_EXECUTABLE} -replace -cs -d ${DVPF_FASTDDS_OUT} -I ${DVPF_IDL_DIR} ${DVPF_IDL_FILES}
  DEPENDS ${DVPF_IDL_FILES}
  COMMENT "fastddsgen: DVPF IDL -> ${DVPF_FASTDDS_OUT}"
  VERBATIM)
dvpf_add_library(dvpf_idl_fastdds GENERATED SOURCES ${DVPF_FASTDDS_SOURCES}
  PUBLIC fastcdr fastrtps)
target_include_directories(dvpf_idl_fastdds PUBLIC
  $<BUILD_INTERFACE:${DVPF_GEN_DIR}> $<INSTALL_INTERFACE:include>)

install(FILES ${DVPF_FASTDDS_HEADERS} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/dvpf_idl/fastdds)
install(FILES ${DVPF_IDL_FILES} DESTINATION share/dvpf_idl/idl)

dvpf_package()
