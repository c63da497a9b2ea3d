cmake_minimum_required(VERSION 3.22)
project(dvpf_cmake VERSION 0.1.0 LANGUAGES NONE)

# The build idiom of every DVPF package: common flags (DvpfCommon.cmake) and the package
# functions (DvpfPackage.cmake). Other packages start with find_package(dvpf_cmake REQUIRED).
set(_dest share/dvpf_cmake/cmake)
install(FILES cmake/DvpfCommon.cmake cmake/DvpfPackage.cmake cmake/DvpfPackageConfig.cmake.in
  cmake/fuzz_replay_main.cpp
  DESTINATION ${_dest})
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/dvpf_cmakeConfig.cmake
  "include(\${CMAKE_CURRENT_LIST_DIR}/DvpfCommon.cmake)\n"
  "include(\${CMAKE_CURRENT_LIST_DIR}/DvpfPackage.cmake)\n")
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/dvpf_cmakeConfig.cmake DESTINATION ${_dest})
install(FILES package.xml DESTINATION share/dvpf_cmake)

# docs/ARCHITECTURE.md's package dependency graph must match the CMake.
include(CTest)
if(BUILD_TESTING)
  find_program(DVPF_PYTHON3 python3 REQUIRED)
  set(_root ${CMAKE_CURRENT_SOURCE_DIR}/../..)
  add_test(NAME dvpf_architecture_package_graph_is_current
    COMMAND ${DVPF_PYTHON3} ${_root}/scripts/package_graph.py --check ${_root}/docs/ARCHITECTURE.md)
endif()
