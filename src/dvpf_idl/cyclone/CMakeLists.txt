# Binary dir of this subdirectory is <build>/gen/dvpf_idl/cyclone (see the parent).
idlc_generate(TARGET dvpf_idl_cyclone_gen FILES ${DVPF_IDL_FILES} INCLUDES ${DVPF_IDL_DIR}
              DEFAULT_EXTENSIBILITY final)
dvpf_add_library(dvpf_idl_cyclone GENERATED
  PRIVATE dvpf_idl_cyclone_gen PUBLIC CycloneDDS::ddsc)
target_include_directories(dvpf_idl_cyclone PUBLIC
  $<BUILD_INTERFACE:${DVPF_GEN_DIR}> $<INSTALL_INTERFACE:include>)
set(_headers "")
foreach(n ${DVPF_IDL_NAMES})
  list(APPEND _headers ${CMAKE_CURRENT_BINARY_DIR}/${n}.h)
endforeach()
install(FILES ${_headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/dvpf_idl/cyclone)
