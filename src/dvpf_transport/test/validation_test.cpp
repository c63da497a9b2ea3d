#include "dvpf/msg/validation.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace dvpf::msg {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

LatticeSpec small_lattice() {
  LatticeSpec s;
  s.x_bins = 4;
  s.y_bins = 3;
  s.z_bins = 2;
  s.yaw_bins = 4;
  return s;
}

// One row of an edge-case table: a mutation of a valid message and the expected problem text.
template <class T>
struct Case {
  std::string name;
  std::function<void(T&)> mutate;
  std::string expect;  // substring of the problem; empty: valid
};

template <class T>
void run_table(const T& valid, const std::vector<Case<T>>& cases) {
  ASSERT_TRUE(validate(valid).ok) << validate(valid).problem;
  for (const auto& c : cases) {
    T m = valid;
    c.mutate(m);
    const Validation v = validate(m);
    if (c.expect.empty()) {
      EXPECT_TRUE(v.ok) << c.name << ": " << v.problem;
    } else {
      EXPECT_FALSE(v.ok) << c.name;
      EXPECT_NE(v.problem.find(c.expect), std::string::npos) << c.name << ": " << v.problem;
    }
  }
}

// Tests pose checks: NaN, Inf and absurd magnitudes (above 1e6) in any field are rejected;
// large plausible values pass.
TEST(ValidationTest, PoseTable) {
  run_table<PoseStamped>(
      PoseStamped{}, {
                         {"nan x", [](auto& m) { m.x_m = kNaN; }, "PoseStamped.x_m is not finite"},
                         {"inf yaw", [](auto& m) { m.yaw_rad = kInf; }, "PoseStamped.yaw_rad"},
                         {"-inf pitch", [](auto& m) { m.pitch_rad = -kInf; }, "pitch_rad"},
                         {"big yaw", [](auto& m) { m.yaw_rad = 1e6; }, ""},
                         {"absurd x", [](auto& m) { m.x_m = 1e30; },
                          "PoseStamped.x_m = 1e+30 is an absurd magnitude"},
                         {"absurd roll", [](auto& m) { m.roll_rad = -1e7; }, "roll_rad"},
                     });
}

// Tests command and odometry checks.
TEST(ValidationTest, CommandAndOdometryTable) {
  run_table<VelocityCommand>(
      VelocityCommand{},
      {
          {"nan vx", [](auto& m) { m.vx_mps = kNaN; }, "vx_mps"},
          {"inf rate", [](auto& m) { m.yaw_rate_radps = kInf; }, "yaw_rate_radps"},
          {"absurd vz", [](auto& m) { m.vz_mps = 1e30; }, "vz_mps = 1e+30 is an absurd magnitude"},
          {"zero", [](auto&) {}, ""},
      });
  run_table<Odometry>(
      Odometry{}, {
                      {"nan covariance", [](auto& m) { m.covariance[5] = kNaN; }, "covariance[5]"},
                      {"nan vz", [](auto& m) { m.vz_mps = kNaN; }, "vz_mps"},
                  });
}

// Tests status and heartbeat enumerations and ranges.
TEST(ValidationTest, StatusAndHeartbeatTable) {
  run_table<VehicleStatus>(
      VehicleStatus{},
      {
          {"unknown mode", [](auto& m) { m.mode = 7; }, "mode = 7"},
          {"battery > 1", [](auto& m) { m.battery_fraction = 1.5; }, "battery_fraction"},
          {"battery nan", [](auto& m) { m.battery_fraction = kNaN; }, "battery_fraction"},
          {"age nan", [](auto& m) { m.last_command_age_s = kNaN; }, "last_command_age_s"},
          {"negative xy limit", [](auto& m) { m.max_speed_xy_mps = -1.0; }, "max_speed_xy_mps"},
          {"inf yaw limit", [](auto& m) { m.max_yaw_rate_radps = kInf; }, "max_yaw_rate_radps"},
          {"nan accel limit", [](auto& m) { m.max_accel_mps2 = kNaN; }, "max_accel_mps2"},
      });
  run_table<Heartbeat>(Heartbeat{}, {{"health 3", [](auto& m) { m.health = 3; }, "health"}});
}

// Tests the operator request / reply checks: an unknown command or mode, a non-finite height, a
// missing client id are rejected.
TEST(ValidationTest, OperatorTable) {
  OperatorRequest rq;
  rq.correlation = {"host/1/1", 1};
  rq.command = static_cast<std::uint8_t>(OperatorCommand::kTakeOff);
  rq.height_m = 1.0;
  run_table<OperatorRequest>(
      rq, {
              {"unknown command", [](auto& m) { m.command = 7; }, "command = 7"},
              {"nan height", [](auto& m) { m.height_m = kNaN; }, "height_m"},
              {"no client", [](auto& m) { m.correlation.client_id.clear(); }, "client_id"},
              {"emergency stop", [](auto& m) { m.command = 4; }, ""},
          });
  OperatorReply rp;
  rp.correlation = {"host/1/1", 1};
  run_table<OperatorReply>(rp, {{"unknown mode", [](auto& m) { m.mode = 9; }, "mode = 9"}});
  FieldApproval fa;
  fa.correlation = {"host/1/1", 1};
  run_table<FieldApproval>(
      fa, {{"no client", [](auto& m) { m.correlation.client_id.clear(); }, "FieldApproval"}});
  FieldApprovalReply far;
  far.correlation = {"host/1/1", 1};
  run_table<FieldApprovalReply>(
      far, {{"no client", [](auto& m) { m.correlation.client_id.clear(); }, "FieldApprovalReply"}});
}

// Tests the clock check: a negative time is rejected, the largest is valid.
TEST(ValidationTest, ClockTable) {
  run_table<Clock>(
      Clock{},
      {
          {"negative", [](auto& m) { m.clock_ns = -1; }, "clock_ns = -1"},
          {"largest", [](auto& m) { m.clock_ns = std::numeric_limits<std::int64_t>::max(); }, ""},
      });
}

// Tests point-cloud size consistency and finiteness.
TEST(ValidationTest, PointCloudTable) {
  PointCloud c;
  c.xyz_m = {1, 2, 3, 4, 5, 6};
  c.rgb = {1, 2, 3, 4, 5, 6};
  run_table<PointCloud>(
      c, {
             {"xyz not multiple of 3", [](auto& m) { m.xyz_m.push_back(1); }, "multiple of 3"},
             {"rgb mismatched", [](auto& m) { m.rgb.pop_back(); }, "rgb.size() = 5"},
             {"no rgb", [](auto& m) { m.rgb.clear(); }, ""},
             {"nan point", [](auto& m) { m.xyz_m[4] = std::numeric_limits<float>::quiet_NaN(); },
              "xyz_m[4]"},
             {"empty",
              [](auto& m) {
                m.xyz_m.clear();
                m.rgb.clear();
              },
              ""},
         });
}

// Tests lattice checks through a voxel grid.
TEST(ValidationTest, VoxelGridTable) {
  VoxelGrid g;
  g.lattice = small_lattice();
  g.indices = {0, 23};
  g.occupancy = {0.0F, 1.0F};
  run_table<VoxelGrid>(
      g, {
             {"index out of range", [](auto& m) { m.indices[1] = 24; }, "indices[1] = 24"},
             {"sizes differ", [](auto& m) { m.occupancy.pop_back(); }, "occupancy.size() = 1"},
             {"occupancy > 1", [](auto& m) { m.occupancy[0] = 2.0F; }, "occupancy[0]"},
             {"x max <= min", [](auto& m) { m.lattice.x_max_m = m.lattice.x_min_m; }, "x_max_m"},
             {"y bins 1", [](auto& m) { m.lattice.y_bins = 1; }, "y_bins = 1"},
             {"negative bins", [](auto& m) { m.lattice.z_bins = -2; }, "z_bins = -2"},
             {"yaw bins 2", [](auto& m) { m.lattice.yaw_bins = 2; }, "yaw_bins = 2"},
             {"nan bound", [](auto& m) { m.lattice.z_min_m = kNaN; }, "z_min_m"},
             {"too many cells",
              [](auto& m) {
                m.lattice.x_bins = 1 << 12;
                m.lattice.y_bins = 1 << 12;
                m.lattice.z_bins = 1 << 12;
              },
              "more than 2^32"},
         });
}

// Tests belief checks: sizes, indices, masses.
TEST(ValidationTest, SparseBeliefTable) {
  SparseBelief b;
  b.lattice = small_lattice();
  b.indices = {0, 95};
  b.probabilities = {0.25, 0.75};
  run_table<SparseBelief>(
      b, {
             {"sizes differ", [](auto& m) { m.indices.push_back(3); }, "indices.size() = 3"},
             {"index out of range", [](auto& m) { m.indices[1] = 96; }, "indices[1] = 96"},
             {"negative mass",
              [](auto& m) {
                m.probabilities = {-0.25, 1.25};
              },
              "probabilities[0]"},
             {"nan mass", [](auto& m) { m.probabilities[1] = kNaN; }, "probabilities[1]"},
             {"mass 0.9", [](auto& m) { m.probabilities[1] = 0.65; }, "sum to 0.9"},
             {"mass within tolerance", [](auto& m) { m.probabilities[1] = 0.7505; }, ""},
             {"nan mean", [](auto& m) { m.mean_yaw_rad = kNaN; }, "mean_yaw_rad"},
             {"empty",
              [](auto& m) {
                m.indices.clear();
                m.probabilities.clear();
              },
              ""},
         });
}

// Tests transition-model and policy-field checks.
TEST(ValidationTest, ModelAndPolicyTable) {
  TransitionModel t;
  t.lattice = small_lattice();
  run_table<TransitionModel>(
      t, {
             {"dt 0", [](auto& m) { m.dt_s = 0.0; }, "dt_s = 0"},
             {"dt nan", [](auto& m) { m.dt_s = kNaN; }, "dt_s"},
             {"negative tap", [](auto& m) { m.kernels[100] = -0.1; }, "kernels[100]"},
         });
  PolicyField f;
  f.lattice = small_lattice();
  f.values_per_cell = 2;
  f.values.assign(96 * 2, 1.0F);
  run_table<PolicyField>(
      f, {
             {"short", [](auto& m) { m.values.pop_back(); }, "values.size() = 191"},
             {"vpc 0", [](auto& m) { m.values_per_cell = 0; }, "values_per_cell = 0"},
             {"nan value", [](auto& m) { m.values[7] = std::numeric_limits<float>::quiet_NaN(); },
              "values[7]"},
             {"negative dt", [](auto& m) { m.dt_s = -0.1; }, "PolicyField.dt_s"},
             {"nan temperature", [](auto& m) { m.temperature = kNaN; }, "temperature"},
             {"negative scale", [](auto& m) { m.action_scale[3] = -1.0; }, "action_scale"},
             {"negative limit", [](auto& m) { m.limits.max_speed_z_mps = -1.0; },
              "PolicyField.limits.max_speed_z_mps"},
             {"nan limit", [](auto& m) { m.limits.max_accel_mps2 = kNaN; }, "max_accel_mps2"},
         });
}

// Tests learner message checks; an unknown request kind stays valid (the server answers it).
TEST(ValidationTest, LearnerTable) {
  LearnerRequest r;
  r.correlation.client_id = "c";
  run_table<LearnerRequest>(
      r, {
             {"no client", [](auto& m) { m.correlation.client_id.clear(); }, "client_id is empty"},
             {"unknown kind", [](auto& m) { m.kind = 200; }, ""},
         });
  LearnerProgress p;
  p.correlation.client_id = "c";
  run_table<LearnerProgress>(p, {
                                    {"fraction 2", [](auto& m) { m.fraction = 2.0F; }, "fraction"},
                                    {"nan loss", [](auto& m) { m.loss = kNaN; }, "loss is NaN"},
                                });
  LearnerReply rep;
  rep.correlation.client_id = "c";
  rep.metrics = {{"loss", kInf}};
  run_table<LearnerReply>(
      rep, {{"nan metric", [](auto& m) { m.metrics[0].value = kNaN; }, "metrics[0] (loss)"}});
}

// Tests cell counts, including non-positive bins.
TEST(ValidationTest, CellCounts) {
  EXPECT_EQ(cell_count(small_lattice()), 96U);
  EXPECT_EQ(cell_count_xyz(small_lattice()), 24U);
  LatticeSpec s = small_lattice();
  s.x_bins = -1;
  EXPECT_EQ(cell_count(s), 0U);
  EXPECT_EQ(cell_count(LatticeSpec{}), 2U * 2U * 2U * 3U);
}

}  // namespace
}  // namespace dvpf::msg
