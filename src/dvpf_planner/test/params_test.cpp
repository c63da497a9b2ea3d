#include "dvpf/planner/params.hpp"

#include <regex>
#include <string>

#include <gtest/gtest.h>

#include "dvpf/testing/expect_throw.hpp"

namespace dvpf::planner {
namespace {

// The ParamsError of parsing `yaml` as "p.yaml" ("" when it parses).
std::string message(const std::string& yaml) {
  return dvpf::testing::error_of<node::ParamsError>(
      [&] { (void)parse_planner_params(yaml, "p.yaml", "."); });
}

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
  EXPECT_TRUE(std::regex_search(message("mode: fly\n"), std::regex("p.yaml: mode: .*fly")));
  EXPECT_TRUE(std::regex_search(message("expert: {radius: 1}\n"),
                                std::regex("expert.radius: unknown key")));
  EXPECT_TRUE(
      std::regex_search(message("expert: {center_m: [1, 2]}\n"), std::regex("expert.center_m")));
  EXPECT_TRUE(std::regex_search(message("policy: {temperature: 0}\n"), std::regex("temperature")));
  EXPECT_TRUE(std::regex_search(message("control_rate_hz: -1\n"), std::regex("control_rate_hz")));
  EXPECT_TRUE(std::regex_search(message("input: magic\n"), std::regex("input")));
  EXPECT_TRUE(std::regex_search(message("input_gate: {confirm_after: 0}\n"),
                                std::regex("input_gate.confirm_after")));
  EXPECT_TRUE(std::regex_search(message("input_gate: {max_stamp_jump_s: -2}\n"),
                                std::regex("input_gate.max_stamp_jump_s")));
  EXPECT_TRUE(std::regex_search(message("input_gate: {window: 3}\n"),
                                std::regex("input_gate.window: unknown key")));
}

// Tests that the input gate's keys round-trip through to_yaml.
TEST(PlannerParamsTest, InputGateRoundTrips) {
  const PlannerParams p = parse_planner_params(
      "input_gate: {max_stamp_jump_s: 2.5, confirm_after: 3}\n", "p.yaml", ".");
  EXPECT_DOUBLE_EQ(p.planner.input_gate.max_stamp_jump_s, 2.5);
  EXPECT_EQ(p.planner.input_gate.confirm_after, 3U);
  const PlannerParams q = parse_planner_params(to_yaml(p), "again.yaml", ".");
  EXPECT_DOUBLE_EQ(q.planner.input_gate.max_stamp_jump_s, 2.5);
  EXPECT_EQ(q.planner.input_gate.confirm_after, 3U);
}

// Tests the safe-update keys: defaults, values, the lattice, errors naming the key, to_yaml.
TEST(PlannerParamsTest, FieldUpdateAndChecksParseAndRoundTrip) {
  const PlannerParams d = parse_planner_params("", "p.yaml", ".");
  EXPECT_EQ(d.field_update, FieldUpdate::kImmediate);
  EXPECT_FALSE(d.field_check.lattice.has_value());
  EXPECT_TRUE(d.field_check.require_limits);
  EXPECT_TRUE(d.field_check.require_provenance);
  const PlannerParams p = parse_planner_params(
      "field_update: operator\nfield_check: {lattice: {x: [-2, 2, 9], y: [-2, 2, 9], "
      "z: [0, 2, 5], yaw_bins: 4}, require_limits: false, require_provenance: false}\n",
      "p.yaml", ".");
  EXPECT_EQ(p.field_update, FieldUpdate::kOperator);
  ASSERT_TRUE(p.field_check.lattice.has_value());
  EXPECT_EQ(p.field_check.lattice->x.bins, 9);
  EXPECT_DOUBLE_EQ(p.field_check.lattice->z.max_m, 2.0);
  EXPECT_EQ(p.field_check.lattice->yaw_bins, 4);
  EXPECT_FALSE(p.field_check.require_limits);
  const PlannerParams q = parse_planner_params(to_yaml(p), "again.yaml", ".");
  EXPECT_EQ(q.field_update, FieldUpdate::kOperator);
  EXPECT_EQ(q.field_check.lattice, p.field_check.lattice);
  EXPECT_FALSE(q.field_check.require_provenance);
  EXPECT_EQ(parse_planner_params("field_update: safe_moment\n", "p.yaml", ".").field_update,
            FieldUpdate::kSafeMoment);
  EXPECT_TRUE(std::regex_search(message("field_update: later\n"),
                                std::regex("p.yaml: field_update: .*later")))
      << message("field_update: later\n");
  EXPECT_TRUE(std::regex_search(message("field_check: {strict: true}\n"),
                                std::regex("field_check.strict: unknown key")));
  EXPECT_TRUE(std::regex_search(
      message("field_check: {lattice: {x: [0, 1], y: [0, 1, 2], z: [0, 1, 2], yaw_bins: 3}}\n"),
      std::regex("field_check.lattice.x")));
  EXPECT_TRUE(std::regex_search(
      message("field_check: {lattice: {x: [1, 0, 2], y: [0, 1, 2], z: [0, 1, 2], yaw_bins: 3}}\n"),
      std::regex("field_check.lattice")));
}

}  // namespace
}  // namespace dvpf::planner
