// The reward and evaluation jobs on a synthetic circle (like the real flights, noise free).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <regex>
#include <sstream>
#include <vector>

#include <gtest/gtest.h>

#include "test_util.hpp"

#include "dvpf/core/angle.hpp"
#include "dvpf/io/json.hpp"
#include "dvpf/learner/evaluate_job.hpp"
#include "dvpf/learner/reward_job.hpp"
#include "dvpf/learner/transition_job.hpp"
#include "dvpf/testing/fixtures.hpp"

namespace dvpf::learner {
namespace {

using dvpf::core::kPi;

using testing::compact;

// A horizontal circle (dvpf_testing's: radius 1.75 m around the origin, 1.4 m/s, z = 0.75 m,
// yaw tangent; actions are the executed velocities).
core::Demonstration circle_demo(double laps, double dt_s = 1.0 / 16.0) {
  return dvpf::testing::circle_demonstration({.dt_s = dt_s, .laps = laps});
}

io::DvpfConfig circle_config() {
  io::DvpfConfig c;
  c.lattice.x = {-2.5, 2.5, 21};  // 0.25 m cells
  c.lattice.y = {-2.5, 2.5, 21};
  c.lattice.z = {0.25, 1.25, 3};
  c.lattice.yaw_bins = 8;
  c.dt_s = 1.0 / 16.0;
  c.training.epochs = 5;
  return c;
}

class RewardJobTest : public ::testing::Test {
 protected:
  void SetUp() override {
    demos_ = {circle_demo(2.0)};
    model_ = learn_transitions(demos_, circle_config()).model;
    options_.train.epochs = 15;
    options_.train.chunk_steps = 32;
    options_.train.vi.gamma = 0.9;
  }
  std::vector<core::Demonstration> demos_;
  core::DynamicsModel model_;
  RewardJobOptions options_;
};

// Tests that the job trains both policies into one consistent bundle, reports progress for
// each and is deterministic.
TEST_F(RewardJobTest, TrainsDvpfAndVanillaIntoOneBundle) {
  int dvpf_calls = 0, vanilla_calls = 0;
  const RewardJobResult r = learn_rewards(
      demos_, model_, options_, [&](core::PolicyKind k, const core::RewardEpochReport&) {
        ++(k == core::PolicyKind::kDvpf ? dvpf_calls : vanilla_calls);
      });
  EXPECT_EQ(dvpf_calls, 15);
  EXPECT_EQ(vanilla_calls, 15);
  EXPECT_NO_THROW(r.policy.validate());
  EXPECT_EQ(r.policy.dynamics.lattice, model_.lattice);
  EXPECT_EQ(r.policy.dynamics.transition.all_logits(), model_.transition.all_logits());
  EXPECT_EQ(r.policy.options.temperature, options_.train.temperature);
  EXPECT_EQ(r.policy.gamma, 0.9);
  EXPECT_LT(r.dvpf_epochs.back().mean_loss, r.dvpf_epochs.front().mean_loss);
  EXPECT_LT(r.vanilla_epochs.back().mean_loss, r.vanilla_epochs.front().mean_loss);
  EXPECT_NE(r.policy.dvpf.q, r.policy.vanilla.q);
  EXPECT_GT(r.policy.speed.global_mean, 0.0);
  EXPECT_EQ(learn_rewards(demos_, model_, options_).policy.dvpf.reward, r.policy.dvpf.reward);
  std::ostringstream json;
  write_reward_metrics_json(json, r, options_);
  EXPECT_TRUE(
      std::regex_search(compact(json.str()), std::regex("\"dvpf\":\\{\"final_loss\":[0-9.e+-]+")))
      << json.str();
  EXPECT_NE(compact(json.str()).find("\"epochs\":15"), std::string::npos);
  // Read back: the values themselves, not only their text.
  const io::Json back = io::Json::parse(json.str());
  EXPECT_EQ(back.at("epochs"), 15);
  EXPECT_EQ(back.at("dvpf").at("epoch_loss").size(), r.dvpf_epochs.size());
  EXPECT_EQ(back.at("dvpf").at("final_loss").get<double>(), r.dvpf_final_loss);
  EXPECT_EQ(back.at("vanilla").at("samples"), r.vanilla_samples);
}

// Tests Table 2 on the synthetic circle: DVPF follows the circle more closely and smoothly than
// the vanilla baseline, and the JSON has the agreed layout.
TEST_F(RewardJobTest, EvaluateGivesTable2DvpfBeatsVanilla) {
  const RewardJobResult r = learn_rewards(demos_, model_, options_);
  EvaluateJobOptions eo;
  eo.rollout.seeds = 3;
  const core::Table2 t = evaluate_table2(r.policy, demos_, eo);
  std::printf("%s", core::format_table2(t, "synthetic circle").c_str());
  EXPECT_EQ(t.dvpf.rollouts, 3u);
  EXPECT_LT(t.dvpf.deviation, 0.03);
  EXPECT_LT(t.dvpf.deviation, t.vanilla.deviation);
  EXPECT_LT(t.dvpf.max_accel, t.vanilla.max_accel);
  std::ostringstream json;
  write_table2_json(json, t, 1, eo);
  EXPECT_TRUE(std::regex_search(
      compact(json.str()),
      std::regex(
          "^\\{\"table2\":\\{\"dvpf\":\\{\"deviation\":[0-9.e+-]+,\"max_accel\":[0-9.e+-]+\\},"
          "\"vanilla\":\\{\"deviation\":[0-9.e+-]+,\"max_accel\":[0-9.e+-]+\\}\\},"
          "\"rollouts\":3,")))
      << json.str();
  // The metrics that a stalled rollout cannot pass, per policy and per demonstration.
  std::printf("%s", format_path_metrics(t, demos_).c_str());
  ASSERT_EQ(t.dvpf.per_demo.size(), 1u);
  // Both fly the whole noise-free circle (progress 100 %); main's stalling vanilla did not, so
  // this was EXPECT_GT. The symmetric deviation still separates them.
  EXPECT_GE(t.dvpf.progress, t.vanilla.progress);
  EXPECT_LT(t.dvpf.symmetric, t.vanilla.symmetric);
  std::ostringstream with_names;
  write_table2_json(with_names, t, 1, eo, demos_);
  EXPECT_TRUE(std::regex_search(
      compact(with_names.str()),
      std::regex("\"metrics\":\\{\"dvpf\":\\{\"progress\":[0-9.e+-]+,\"symmetric_deviation\":"
                 "[0-9.e+-]+,\"stuck_fraction\":[0-9.e+-]+,\"takeoff\":(null|[0-9.e+-]+),"
                 "\"landing\":(null|[0-9.e+-]+),.*\"per_demo\":\\[\\{\"demo\":\"")))
      << with_names.str();
  EXPECT_NE(compact(with_names.str()).find("\"demonstrations\":[{\"name\":"), std::string::npos)
      << with_names.str();
}

// Tests that demonstrations at another step than the model's are refused with both named.
TEST_F(RewardJobTest, RejectsDemonstrationsAtAnotherStep) {
  const std::vector<core::Demonstration> slow{circle_demo(0.5, 0.1)};
  try {
    learn_rewards(slow, model_, options_);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_TRUE(
        std::regex_search(e.what(), std::regex("'circle' has dt_s 0.1 s, the model 0.0625")))
        << e.what();
  }
  const RewardJobResult r = learn_rewards(demos_, model_, [] {
    RewardJobOptions o;
    o.train.epochs = 1;
    return o;
  }());
  EXPECT_THROW(evaluate_table2(r.policy, slow), std::invalid_argument);
  EXPECT_THROW(evaluate_table2(r.policy, {}), std::invalid_argument);
  EXPECT_THROW(learn_rewards({}, model_, options_), std::invalid_argument);
}

// |v_xy| (m/s) the DVPF field of `r` commands along the demonstrated circle: mean and max.
struct CommandedXy {
  double mean = 0.0;
  double max = 0.0;
};
CommandedXy commanded_xy(const RewardJobResult& r, const core::Demonstration& d) {
  core::VectorPolicyField field = r.policy.field(core::PolicyKind::kDvpf);
  CommandedXy out;
  for (const core::State4& s : d.state) {
    const core::Velocity4 v = field.command(s);
    out.mean += std::hypot(v[0], v[1]);
    out.max = std::max(out.max, std::hypot(v[0], v[1]));
  }
  out.mean /= static_cast<double>(d.state.size());
  return out;
}

// Tests that with vehicle limits the job reports how much of the demonstrations exceeded them
// and fits the speed model on shaped actions: the learned field then commands about the
// horizontal limit along the circle (1.0 m/s) where without limits it asks for the
// demonstrated 1.4 m/s; the reward (directions) is the same either way; and the policy carries
// the limits, so no command of its field exceeds them (a hard bound, at every lattice point).
TEST_F(RewardJobTest, VehicleLimitsBoundTheSpeedModelAndAreReported) {
  const RewardJobResult free = learn_rewards(demos_, model_, options_);
  EXPECT_EQ(free.limits.over_limits, 0U);  // no limits: nothing exceeds
  RewardJobOptions limited = options_;
  limited.vehicle_limits = {1.0, 1.0, 2.0, 0.0};
  const RewardJobResult r = learn_rewards(demos_, model_, limited);
  EXPECT_GT(r.limits.steps, 200U);                  // two laps at 16 Hz: 251 steps
  EXPECT_EQ(r.limits.over_limits, r.limits.steps);  // the circle is flown at 1.4 m/s
  EXPECT_EQ(r.limits.over_xy, r.limits.steps);
  EXPECT_EQ(r.limits.over_yaw_rate, 0U);  // 0.8 rad/s < 2.0
  EXPECT_NEAR(r.limits.max_xy_mps, 1.4, 0.01);
  EXPECT_DOUBLE_EQ(r.limits.fraction_over(), 1.0);
  EXPECT_EQ(r.policy.dvpf.reward, free.policy.dvpf.reward);
  EXPECT_LT(r.policy.speed.global_mean, free.policy.speed.global_mean);
  EXPECT_EQ(free.policy.options.limits, core::VehicleLimits{});
  EXPECT_EQ(r.policy.options.limits, limited.vehicle_limits);
  const CommandedXy v_free = commanded_xy(free, demos_[0]);
  const CommandedXy v_limited = commanded_xy(r, demos_[0]);
  std::printf(
      "[measured] commanded |v_xy| on the circle: mean %.3f / max %.3f m/s free, mean %.3f / "
      "max %.3f m/s within a 1.0 m/s limit\n",
      v_free.mean, v_free.max, v_limited.mean, v_limited.max);
  EXPECT_GT(v_free.mean, 1.15);
  EXPECT_GT(v_free.max, 1.0);  // without the limits the field does ask for more
  // The field's speed scales with the demonstrated speeds it was fitted on (1.4 -> 1.0 m/s),
  // within 10 %, and no command exceeds the limits: on the circle ...
  EXPECT_LT(v_limited.mean, v_free.mean * (1.0 / 1.4) * 1.1);
  EXPECT_GT(v_limited.mean, 0.7);
  EXPECT_LE(v_limited.max, 1.0 + 1e-9);
  // ... and at every lattice point, for both kinds.
  core::VectorPolicyField field = r.policy.field(core::PolicyKind::kDvpf);
  core::VectorPolicyField vanilla = r.policy.field(core::PolicyKind::kVanilla);
  const core::Lattice lattice(r.policy.dynamics.lattice);
  for (std::size_t c = 0; c < lattice.size(); ++c) {
    const core::State4 s = lattice.point(c);
    ASSERT_FALSE(core::exceeds_limits(field.command(s), limited.vehicle_limits)) << "cell " << c;
    ASSERT_FALSE(core::exceeds_limits(vanilla.command(s), limited.vehicle_limits)) << "cell " << c;
  }
  // The file keeps them: a policy loaded elsewhere is bounded the same way.
  EXPECT_EQ(io::decode_policy(io::encode_policy(r.policy), "p").options.limits,
            limited.vehicle_limits);
  std::ostringstream json;
  write_reward_metrics_json(json, r, limited);
  EXPECT_NE(compact(json.str()).find("\"fraction_over\":1"), std::string::npos) << json.str();
  EXPECT_EQ(io::Json::parse(json.str()).at("vehicle_limits").at("fraction_over").get<double>(),
            r.limits.fraction_over());
  limited.vehicle_limits.max_speed_z_mps = -1.0;
  EXPECT_THROW(learn_rewards(demos_, model_, limited), std::invalid_argument);
}

// A real flight's shape: rest on the floor, a slow take-off (0.16 m/s) to 0.5 m, a 5 s hover
// with position-hold jitter (seeded), then 1.5 laps of the 1.4 m/s circle at 0.75 m (climbing
// the last 0.25 m in the first quarter lap).
core::Demonstration takeoff_hover_circle_demo(std::uint64_t seed) {
  core::Demonstration d;
  d.name = "takeoff-hover-circle";
  d.dt_s = 1.0 / 16.0;
  const double radius = 1.75, omega = 1.4 / radius, yaw0 = kPi / 2.0;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> jitter(0.0, 0.06);
  const auto add = [&](double x, double y, double z, double yaw) {
    d.state.emplace_back(x, y, z, std::remainder(yaw, 2.0 * kPi));
  };
  for (int t = 0; t < 16; ++t) add(radius, 0.0, 0.08, yaw0);                     // 1 s on the floor
  for (double z = 0.08; z < 0.5; z += 0.16 * d.dt_s) add(radius, 0.0, z, yaw0);  // take-off
  const core::State4 hold(radius, 0.0, 0.5, yaw0);
  core::State4 h = hold;
  for (int t = 0; t < 80; ++t) {  // hover: a jittering position hold at the take-off point
    for (int i = 0; i < 3; ++i) h[i] += 0.3 * (hold[i] - h[i]) + jitter(rng);
    add(h[0], h[1], h[2], yaw0);
  }
  const auto steps = static_cast<std::size_t>(1.5 * 2.0 * kPi / omega / d.dt_s);
  for (std::size_t t = 0; t <= steps; ++t) {
    const double phase = omega * d.dt_s * static_cast<double>(t);
    const double z = 0.5 + 0.25 * std::min(1.0, phase / (kPi / 2.0));
    add(radius * std::cos(phase), radius * std::sin(phase), z, phase + yaw0);
  }
  for (std::size_t t = 0; t + 1 < d.state.size(); ++t) d.action.push_back(d.executed_velocity(t));
  return d;
}

// Tests that the vanilla QMDP-RCNN, learned with the defaults from a flight that takes off
// slowly, hovers and then flies a circle, flies along the demonstration (coarsely) from the
// take-off point: it must move along the path, not stall over the take-off point. On main's
// vanilla (one-hot of the dominant action of every step that DVPF trains on) it climbed into
// the hover column and alternated between two cells (progress 3 %, stuck 100 %).
TEST(RewardJobVanillaTest, VanillaFliesAlongATakeOffHoverCircleDemonstration) {
  const std::vector<core::Demonstration> demos{takeoff_hover_circle_demo(7)};
  io::DvpfConfig config = circle_config();
  config.lattice.z = {0.0, 1.5, 7};  // 0.25 m cells from the floor up
  const core::DynamicsModel model = learn_transitions(demos, config).model;
  const auto measure = [&](const RewardJobOptions& o, const char* label) {
    const RewardJobResult r = learn_rewards(demos, model, o);
    EvaluateJobOptions eo;
    eo.rollout.seeds = 3;
    const core::Table2 t = evaluate_table2(r.policy, demos, eo);
    std::printf(
        "[measured] %s: vanilla progress %.3f stuck %.3f symmetric %.4f max acc %.4f; "
        "dvpf progress %.3f stuck %.3f symmetric %.4f max acc %.4f\n",
        label, t.vanilla.progress, t.vanilla.stuck_fraction, t.vanilla.symmetric,
        t.vanilla.max_accel, t.dvpf.progress, t.dvpf.stuck_fraction, t.dvpf.symmetric,
        t.dvpf.max_accel);
    return t;
  };
  RewardJobOptions options;
  options.train.epochs = 15;
  options.train.chunk_steps = 32;
  const core::Table2 t = measure(options, "defaults");
  EXPECT_GT(t.vanilla.progress, 0.8);
  EXPECT_LT(t.vanilla.stuck_fraction, 0.5);
  // Discrete actions stay jerkier than DVPF's continuous ones.
  EXPECT_LT(t.dvpf.max_accel, t.vanilla.max_accel);
  // main's vanilla, for the record: one-hot of each step's dominant action on DVPF's steps.
  RewardJobOptions old = options;
  old.vanilla_target = core::RewardTrainOptions::Target::kOneHot;
  old.vanilla_steps = options.train.steps;
  old.policy.vanilla_scaled_speed = 1.0;  // one cell per step
  measure(old, "main's vanilla");
}

}  // namespace
}  // namespace dvpf::learner
