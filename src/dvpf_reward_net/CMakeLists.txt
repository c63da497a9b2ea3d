cmake_minimum_required(VERSION 3.22)
project(dvpf_reward_net VERSION 0.1.0 LANGUAGES CXX)
find_package(dvpf_cmake REQUIRED)

# Paper Table 3: a fully convolutional reward network (LibTorch) on OctoMap features of the
# simulator's RGB point clouds, trained by QMDP-RCNN inverse RL over many worlds.
dvpf_find_package(dvpf_core)
dvpf_find_package(dvpf_io)
dvpf_find_package(dvpf_sim)
dvpf_find_package(Torch)
dvpf_find_package(octomap)
dvpf_find_package(PCL 1.10 COMPONENTS common filters)

dvpf_add_library(dvpf_reward_net
  SOURCES src/color_map.cpp src/reward_network.cpp src/goal_task.cpp src/net_trainer.cpp
  SYSTEM_INCLUDES ${OCTOMAP_INCLUDE_DIRS} ${PCL_INCLUDE_DIRS}
  PUBLIC dvpf_core::dvpf_core dvpf_sim::dvpf_sim ${TORCH_LIBRARIES} ${PCL_LIBRARIES}
  PRIVATE ${OCTOMAP_LIBRARIES})

dvpf_add_executable(dvpf_reward_net_main SOURCES src/main.cpp OUTPUT_NAME dvpf_reward_net
  LIBS dvpf_reward_net dvpf_io::dvpf_io)

include(CTest)
if(BUILD_TESTING)
  find_package(dvpf_testing REQUIRED)
  dvpf_add_gtest(dvpf_reward_net_test
    SOURCES test/color_map_test.cpp test/reward_network_test.cpp test/net_trainer_test.cpp
    LIBS dvpf_reward_net dvpf_testing::dvpf_testing)
  add_test(NAME dvpf_reward_net_cli_help COMMAND dvpf_reward_net_main --help)
  add_test(NAME dvpf_reward_net_cli_rejects_unknown_option
    COMMAND dvpf_reward_net_main reward-net --bogus)
  set_tests_properties(dvpf_reward_net_cli_rejects_unknown_option PROPERTIES WILL_FAIL TRUE)
  add_test(NAME dvpf_reward_net_cli_rejects_bad_gradient
    COMMAND dvpf_reward_net_main reward-net --gradient sideways
      --out ${CMAKE_CURRENT_BINARY_DIR}/unused.net)
  set_tests_properties(dvpf_reward_net_cli_rejects_bad_gradient PROPERTIES
    PASS_REGULAR_EXPRESSION "--gradient: 'sideways': must be held-fixed or fixed-point")
endif()

find_package(benchmark QUIET)
if(benchmark_FOUND)
  dvpf_add_executable(dvpf_reward_net_bench SOURCES bench/reward_net_bench.cpp
    LIBS dvpf_reward_net benchmark::benchmark
    DESTINATION ${CMAKE_INSTALL_LIBDIR}/dvpf_reward_net)
endif()

dvpf_package()
