#include "dvpf/planner/params.hpp"

#include <regex>

#include <gtest/gtest.h>

namespace dvpf::planner {
namespace {

// Tests that the shipped files parse and `input: auto` follows the mode.
TEST(PlannerParamsTest, ShippedFilesParse) {
  const PlannerParams d = load_planner_params(DVPF_PLANNER_SOURCE_DIR "/config/planner.yaml");
  EXPECT_EQ(d.planner.mode, PlannerMode::kDvpf);
  EXPECT_EQ(d.input, PlannerInput::kBelief);
  EXPECT_DOUBLE_EQ(d.planner.expert.radius_m, 1.75);
  const PlannerParams e =
      load_planner_params(DVPF_PLANNER_SOURCE_DIR "/config/planner_expert.yaml");
  EXPECT_EQ(e.planner.mode, PlannerMode::kExpert);
  EXPECT_EQ(e.input, PlannerInput::kPose);
}

// Tests that bad values name the key.
TEST(PlannerParamsTest, BadValuesNameTheKey) {
  const auto message = [](const std::string& yaml) {
    try {
      (void)parse_planner_params(yaml, "p.yaml", ".");
    } catch (const node::ParamsError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_TRUE(std::regex_search(message("mode: fly\n"), std::regex("p.yaml: mode: .*fly")));
  EXPECT_TRUE(std::regex_search(message("expert: {radius: 1}\n"),
                                std::regex("expert.radius: unknown key")));
  EXPECT_TRUE(
      std::regex_search(message("expert: {center_m: [1, 2]}\n"), std::regex("expert.center_m")));
  EXPECT_TRUE(std::regex_search(message("policy: {temperature: 0}\n"), std::regex("temperature")));
  EXPECT_TRUE(std::regex_search(message("control_rate_hz: -1\n"), std::regex("control_rate_hz")));
  EXPECT_TRUE(std::regex_search(message("input: magic\n"), std::regex("input")));
}

}  // namespace
}  // namespace dvpf::planner
