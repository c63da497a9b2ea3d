#include "dvpf/learner/transition_job.hpp"

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dvpf/io/json.hpp"

namespace dvpf::learner {
namespace {

// A horizontal circle of radius 1.5 m at 1 m/s with a slow climb, sampled at dt.
core::Demonstration circle(double dt_s, double climb_mps) {
  core::Demonstration d;
  d.name = "circle";
  d.dt_s = dt_s;
  const int steps = 400;
  for (int k = 0; k <= steps; ++k) {
    const double t = dt_s * k;
    const double phi = t / 1.5;
    d.state.emplace_back(1.5 * std::cos(phi), 1.5 * std::sin(phi), 0.5 + climb_mps * t, phi);
  }
  for (int k = 0; k < steps; ++k)
    d.action.push_back(d.executed_velocity(static_cast<std::size_t>(k)));
  return d;
}

io::DvpfConfig small_config() {
  io::DvpfConfig c;
  c.training.epochs = 8;
  return c;
}

// Tests that learning on a clean circle gives a Table 1 close to 1 for the horizontal actions.
TEST(TransitionJobTest, LearnsCircleDynamics) {
  const std::vector<core::Demonstration> demos = {circle(0.0625, 0.0)};
  const io::DvpfConfig c = small_config();
  int epochs_seen = 0;
  const TransitionJobResult r =
      learn_transitions(demos, c, [&](const core::TransitionEpochReport&) { ++epochs_seen; });
  EXPECT_EQ(epochs_seen, 8);
  EXPECT_EQ(r.training_samples, 400u);
  EXPECT_EQ(r.clamped_states, 0u);
  EXPECT_EQ(r.skipped_samples, 0u);
  EXPECT_TRUE(std::isfinite(r.final_loss));
  EXPECT_EQ(r.model.lattice, c.lattice);
  EXPECT_EQ(r.model.dt_s, c.dt_s);
  for (int j = 0; j < 4; ++j) {
    EXPECT_GT(r.table1.count[static_cast<std::size_t>(j)], 0u);
    EXPECT_GT(r.table1.cosine[static_cast<std::size_t>(j)], 0.95)
        << core::kActionNames[static_cast<std::size_t>(j)];
  }
  EXPECT_GT(r.table1.all, 0.95);
}

// Tests that steps with a near-zero action (resting) are not trained on.
TEST(TransitionJobTest, SkipsNearZeroActions) {
  core::Demonstration d = circle(0.0625, 0.0);
  for (int k = 0; k < 50; ++k) {  // 50 resting steps at the end
    d.state.push_back(d.state.back() + core::State4(1e-4, 0, 0, 0));
    d.action.push_back(d.executed_velocity(d.action.size()));
  }
  const std::vector<core::Demonstration> demos = {d};
  const TransitionJobResult r = learn_transitions(demos, small_config());
  EXPECT_EQ(r.skipped_samples, 50u);
  EXPECT_EQ(r.training_samples, 400u);
}

// Tests that demonstrations resampled with another step are rejected.
TEST(TransitionJobTest, RejectsMismatchedStep) {
  const std::vector<core::Demonstration> demos = {circle(0.1, 0.0)};
  EXPECT_THROW(learn_transitions(demos, small_config()), std::invalid_argument);
  EXPECT_THROW(learn_transitions({}, small_config()), std::invalid_argument);
}

// Tests the printed layout: action names in paper order, "-" for an action without samples.
TEST(TransitionJobTest, FormatsTable1InPaperLayout) {
  core::Table1 t;
  t.cosine = {0.9, 0.8, 0.7, 0.6, 0.5, 0.4, 0.3, std::nan("")};
  t.count = {1, 2, 3, 4, 5, 6, 7, 0};
  t.all = 0.75;
  t.samples = 28;
  const std::string s = format_table1(t);
  EXPECT_NE(s.find("      +x      -x      +y      -y      +z      -z    +yaw    -yaw     all"),
            std::string::npos)
      << s;
  EXPECT_NE(
      s.find("cosine      0.9000  0.8000  0.7000  0.6000  0.5000  0.4000  0.3000       -  0.7500"),
      std::string::npos)
      << s;
  EXPECT_NE(
      s.find("samples          1       2       3       4       5       6       7       0      28"),
      std::string::npos)
      << s;
}

// Tests that the metrics JSON holds table1 with null for empty actions and the sample count.
TEST(TransitionJobTest, WritesMetricsJson) {
  TransitionJobResult r;
  r.table1.cosine = {0.5, 0.25, 1, 1, 1, 1, 1, std::nan("")};
  r.table1.count = {1, 1, 1, 1, 1, 1, 1, 0};
  r.table1.all = 0.875;
  r.table1.samples = 7;
  r.training_samples = 9;
  std::ostringstream out;
  write_metrics_json(out, r, io::DvpfConfig{});
  const std::string j = out.str();
  for (const char* s : {"\"table1\": {\n    \"+x\": 0.5,\n    \"-x\": 0.25,", "\"-yaw\": null,",
                        "\"all\": 0.875\n  },\n  \"samples\": 7,", "\"training_samples\": 9"}) {
    EXPECT_NE(j.find(s), std::string::npos) << s << " in\n" << j;
  }
  // Read back: null where an action has no samples, counts and numbers as written.
  const io::Json back = io::Json::parse(j);
  EXPECT_EQ(back.begin().key(), "table1");
  EXPECT_TRUE(back.at("table1").at("-yaw").is_null());
  EXPECT_EQ(back.at("table1").at("+x").get<double>(), 0.5);
  EXPECT_EQ(back.at("counts").at("-yaw"), 0);
  EXPECT_EQ(back.at("samples"), 7);
  EXPECT_EQ(back.at("training_samples"), 9);
}

}  // namespace
}  // namespace dvpf::learner
