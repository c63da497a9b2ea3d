# Common build settings for every DVPF package (find_package(dvpf_cmake) includes this file).
include_guard(GLOBAL)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# Installed binaries find their own package's libraries ($ORIGIN/../lib) and the other
# packages' libraries (the link path) without LD_LIBRARY_PATH. The one place for RPATH rules;
# dvpf_add_executable(... DT_RPATH) adds the one exception (see DvpfPackage.cmake).
include(GNUInstallDirs)
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
set(CMAKE_INSTALL_RPATH_USE_LINK_PATH ON)

# Target CPU for the numerical kernels. "native" is right for the machine that runs the
# benchmarks and tests; set -DDVPF_MARCH=x86-64-v3 (or empty) when building for another host.
set(DVPF_MARCH "native" CACHE STRING "-march value for project code (empty: compiler default)")

# libFuzzer build (`./dvpf fuzz`): clang, every project target instrumented for coverage
# and built with ASan + UBSan, and the packages' fuzz/ targets built (dvpf_add_fuzzer).
option(DVPF_FUZZ "Build the libFuzzer targets with ASan+UBSan (clang only; see ./dvpf fuzz)" OFF)
if(DVPF_FUZZ AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "DVPF_FUZZ=ON needs clang (CC=clang CXX=clang++); use ./dvpf fuzz")
endif()
set(DVPF_FUZZ_FLAGS -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                    -fno-omit-frame-pointer -g)

# Warnings are errors in project code (never applied to generated or third-party code).
function(dvpf_project_target target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
                                           -Wold-style-cast -Wcast-align -Woverloaded-virtual
                                           -Wnull-dereference -Wdouble-promotion -Werror)
  # One Eigen ABI for every DVPF target and its consumers, whatever -march each was built
  # with: with AVX-512 Eigen would otherwise align fixed-size types to 64 bytes in some
  # translation units and 16 in others, and objects shared between them would be corrupt.
  get_target_property(_type ${target} TYPE)
  if(_type STREQUAL "INTERFACE_LIBRARY")
    target_compile_definitions(${target} INTERFACE EIGEN_MAX_STATIC_ALIGN_BYTES=16)
  elseif(_type MATCHES "LIBRARY")
    target_compile_definitions(${target} PUBLIC EIGEN_MAX_STATIC_ALIGN_BYTES=16)
  else()
    target_compile_definitions(${target} PRIVATE EIGEN_MAX_STATIC_ALIGN_BYTES=16)
  endif()
  if(DVPF_FUZZ AND NOT _type STREQUAL "INTERFACE_LIBRARY")
    target_compile_options(${target} PRIVATE ${DVPF_FUZZ_FLAGS})
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
  if(DVPF_MARCH)
    # GCC 12 reports false "maybe-uninitialized" positives inside its own AVX-512 intrinsic
    # headers (the `__m256d __Y = __Y;` idiom) once Eigen is inlined with -march=native.
    target_compile_options(${target} PRIVATE -march=${DVPF_MARCH} -Wno-maybe-uninitialized)
  endif()
endfunction()

# Registers a GoogleTest executable with CTest (one ctest entry per test case).
function(dvpf_add_gtest name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_executable(${name} ${ARG_SOURCES})
  dvpf_project_target(${name})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  # The test support of every package's tests, when the package found it
  # (find_package(dvpf_testing REQUIRED) inside if(BUILD_TESTING)).
  if(TARGET dvpf_testing::dvpf_testing)
    target_link_libraries(${name} PRIVATE dvpf_testing::dvpf_testing)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

# A fuzz target. With DVPF_FUZZ=ON: `name`, a libFuzzer executable (./dvpf fuzz runs it). Without:
# `name`_replay, a test that runs the same LLVMFuzzerTestOneInput once on every checked-in input
# of the target, its seed corpus fuzz/corpus/CORPUS/ and its crash regressions
# fuzz/regressions/CORPUS/ (so every crash found stays a regression test of ./dvpf test). The
# dictionary is fuzz/CORPUS.dict.
function(dvpf_add_fuzzer name)
  cmake_parse_arguments(ARG "" "CORPUS" "SOURCES;LIBS;INCLUDES" ${ARGN})
  if(DVPF_FUZZ)
    add_executable(${name} ${ARG_SOURCES})
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  else()
    set(name ${name}_replay)
    add_executable(${name} ${ARG_SOURCES} ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/fuzz_replay_main.cpp)
    add_test(NAME ${name} COMMAND ${name} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/${ARG_CORPUS}
                                          ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/regressions/${ARG_CORPUS})
  endif()
  dvpf_project_target(${name})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS})
  target_include_directories(${name} PRIVATE ${ARG_INCLUDES})
endfunction()
