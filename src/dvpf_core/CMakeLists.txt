cmake_minimum_required(VERSION 3.22)
project(dvpf_core VERSION 0.1.0 LANGUAGES CXX)
find_package(dvpf_cmake REQUIRED)

# dvpf_core is pure numerics: it links Eigen and the standard library, nothing else
# (no DDS, no files, no clocks). Keep it that way.
dvpf_find_package(Eigen3 3.4 NO_MODULE)
dvpf_find_package(Threads)

file(GLOB DVPF_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/planning/*.cpp)
dvpf_add_library(dvpf_core STATIC SOURCES ${DVPF_CORE_SOURCES}
  PUBLIC Eigen3::Eigen Threads::Threads)

include(CTest)
if(BUILD_TESTING)
  find_package(dvpf_testing REQUIRED)
  file(GLOB DVPF_CORE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/*_test.cpp)
  dvpf_add_gtest(dvpf_core_test SOURCES ${DVPF_CORE_TESTS} LIBS dvpf_core)

  # The same tests once more against a core built with AddressSanitizer + UBSan.
  option(DVPF_CORE_SANITIZER_TESTS "Also run dvpf_core tests under ASan+UBSan" ON)
  if(DVPF_CORE_SANITIZER_TESTS)
    set(_san -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
    add_library(dvpf_core_asan STATIC ${DVPF_CORE_SOURCES})
    dvpf_project_target(dvpf_core_asan)
    target_include_directories(dvpf_core_asan PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
    target_link_libraries(dvpf_core_asan PUBLIC Eigen3::Eigen Threads::Threads)
    # GCC 12 misreports its own AVX-512 intrinsic headers as uninitialised at -O1 (the
    # `__m256d __Y = __Y;` idiom); the Release build keeps the warning.
    target_compile_options(dvpf_core_asan PUBLIC ${_san} -O1 -g -Wno-uninitialized)
    target_link_options(dvpf_core_asan PUBLIC ${_san})
    add_executable(dvpf_core_test_asan ${DVPF_CORE_TESTS})
    dvpf_project_target(dvpf_core_test_asan)
    target_compile_definitions(dvpf_core_test_asan PRIVATE DVPF_SANITIZER_BUILD=1)
    target_link_libraries(dvpf_core_test_asan PRIVATE dvpf_core_asan GTest::gtest GTest::gtest_main
      dvpf_testing::dvpf_testing)
    # One ctest entry: the whole suite under the sanitizers.
    add_test(NAME dvpf_core_test_asan COMMAND dvpf_core_test_asan --gtest_brief=1)
    set_tests_properties(dvpf_core_test_asan PROPERTIES TIMEOUT 900
      ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1:abort_on_error=1;UBSAN_OPTIONS=print_stacktrace=1")
  endif()

  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    file(GLOB DVPF_CORE_BENCH CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp)
    if(DVPF_CORE_BENCH)
      dvpf_add_executable(dvpf_core_bench SOURCES ${DVPF_CORE_BENCH}
        LIBS dvpf_core benchmark::benchmark DESTINATION ${CMAKE_INSTALL_LIBDIR}/dvpf_core)
    endif()
  endif()
endif()

dvpf_package()
