#include "dvpf/estimator/params.hpp"

#include <regex>

#include <gtest/gtest.h>

namespace dvpf::estimator {
namespace {

// Tests that the shipped default files parse to the built-in defaults.
TEST(EstimatorParamsTest, ShippedDefaultsParse) {
  const BeliefTrackerParams t =
      load_belief_tracker_params(DVPF_ESTIMATOR_SOURCE_DIR "/config/belief_tracker.yaml");
  EXPECT_EQ(t.common.node_name, "belief_tracker");
  EXPECT_DOUBLE_EQ(t.nominal_move_probability, 0.6);
  EXPECT_EQ(t.tracker.command_timeout_ns, 500'000'000);
  EXPECT_DOUBLE_EQ(t.dt_s, 0.0625);
  const PerceptionParams p =
      load_perception_params(DVPF_ESTIMATOR_SOURCE_DIR "/config/perception.yaml");
  EXPECT_EQ(p.voxelizer.max_points, 1'000'000U);
  EXPECT_EQ(p.lattice.x.bins, 34);
}

// Tests that unknown keys, wrong types and out-of-range values name the key.
TEST(EstimatorParamsTest, BadValuesNameTheKey) {
  const auto message = [](const std::string& yaml) {
    try {
      (void)parse_belief_tracker_params(yaml, "t.yaml", ".");
    } catch (const node::ParamsError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_TRUE(std::regex_search(message("tracker: {gate: 1}\n"),
                                std::regex("t.yaml: tracker.gate: unknown key")));
  EXPECT_TRUE(std::regex_search(message("tracker: {gate_sigma: lots}\n"),
                                std::regex("tracker.gate_sigma: expected a number, got 'lots'")));
  EXPECT_TRUE(std::regex_search(message("dds: {domain_id: 300}\n"), std::regex("domain_id")));
  EXPECT_TRUE(std::regex_search(message("nominal_move_probability: 2\n"),
                                std::regex("nominal_move_probability")));
  EXPECT_TRUE(std::regex_search(message("config_file: missing.yaml\n"), std::regex("config_file")));
}

}  // namespace
}  // namespace dvpf::estimator
