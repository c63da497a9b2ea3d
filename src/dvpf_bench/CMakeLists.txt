cmake_minimum_required(VERSION 3.22)
project(dvpf_bench VERSION 0.1.0 LANGUAGES CXX)
find_package(dvpf_cmake REQUIRED)

# dvpf_core's kernels beside their LibTorch peers (`dvpf_bench`, `./dvpf bench`). A benchmark,
# not a timed test: ctest only checks that the peers compute what dvpf_core computes. LibTorch
# is found as in dvpf_reward_net (Debian's libtorch-dev); no PCL here, so none of the PCL /
# Torch include-order caveats of dvpf_reward_net apply.
dvpf_find_package(dvpf_core)
dvpf_find_package(dvpf_io)
dvpf_find_package(Torch)

dvpf_add_library(dvpf_bench_peers STATIC SOURCES src/torch_peers.cpp
  PUBLIC dvpf_core::dvpf_core ${TORCH_LIBRARIES})

dvpf_add_executable(dvpf_bench SOURCES src/main.cpp LIBS dvpf_bench_peers dvpf_io::dvpf_io)

include(CTest)
if(BUILD_TESTING)
  dvpf_add_gtest(dvpf_bench_peers_test SOURCES test/torch_peers_test.cpp LIBS dvpf_bench_peers)
  add_test(NAME dvpf_bench_cli_help COMMAND dvpf_bench --help)
  add_test(NAME dvpf_bench_cli_rejects_unknown_case COMMAND dvpf_bench --only bogus)
  set_tests_properties(dvpf_bench_cli_rejects_unknown_case PROPERTIES WILL_FAIL TRUE)
endif()

dvpf_package()
