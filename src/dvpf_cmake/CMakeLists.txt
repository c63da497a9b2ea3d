cmake_minimum_required(VERSION 3.22)
project(dvpf_cmake VERSION 0.1.0 LANGUAGES NONE)

# The build idiom of every DVPF package: common flags (DvpfCommon.cmake) and the package
# functions (DvpfPackage.cmake). Other packages start with find_package(dvpf_cmake REQUIRED).
set(_dest share/dvpf_cmake/cmake)
install(FILES cmake/DvpfCommon.cmake cmake/DvpfPackage.cmake cmake/DvpfPackageConfig.cmake.in
  DESTINATION ${_dest})
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/dvpf_cmakeConfig.cmake
  "include(\${CMAKE_CURRENT_LIST_DIR}/DvpfCommon.cmake)\n"
  "include(\${CMAKE_CURRENT_LIST_DIR}/DvpfPackage.cmake)\n")
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/dvpf_cmakeConfig.cmake DESTINATION ${_dest})
install(FILES package.xml DESTINATION share/dvpf_cmake)
