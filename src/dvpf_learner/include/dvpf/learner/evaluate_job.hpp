// The evaluation job behind `dvpf_learn evaluate` and the learner service's "plan": rolls the
// DVPF and the vanilla policy of a DVPF-POLICY bundle out from start states near each
// demonstration's start and measures the paper's Table 2 (trajectory deviation and maximum
// acceleration, normalised by the lattice diagonal). No argument parsing, no file access.
#pragma once

#include <functional>
#include <ostream>
#include <span>
#include <string>
#include <string_view>

#include "dvpf/core/demonstration.hpp"
#include "dvpf/core/rollout.hpp"
#include "dvpf/io/policy_file.hpp"

namespace dvpf::learner {

struct EvaluateJobOptions {
  /// Seeds per demonstration, start noise, length (0: the demonstration's), metric. The step
  /// is always the policy's dt_s.
  core::RolloutOptions rollout = default_rollout_options();
  /// First-order velocity lag of the kinematic plant (0: the command is executed exactly).
  double plant_lag_s = 0.0;
  /// Keep the plant inside the lattice's metric box (walls and ground).
  bool bounded = true;

  /// 5 seeds per demonstration, 0.05 m / 0.05 rad start noise, seed 1, deviation to the path.
  static core::RolloutOptions default_rollout_options();
};

/// Sees every rollout of evaluate_table2 (which policy, which demonstration, which seed).
using Table2RolloutObserver = std::function<void(core::PolicyKind kind, std::size_t demo, int seed,
                                                 std::span<const core::State4> states)>;

/// Table 2 of the bundle's two policies on the kinematic plant; paired start states (the same
/// for both policies). Throws std::invalid_argument when a demonstration's dt_s differs from
/// the policy's, or there is no demonstration. `observer` (optional) sees each rollout.
core::Table2 evaluate_table2(const io::PolicyBundle& policy,
                             std::span<const core::Demonstration> demos,
                             const EvaluateJobOptions& options = {},
                             const Table2RolloutObserver& observer = {});

/// Rollouts as CSV, one row per state: `policy,demo,seed,t,x,y,z,yaw` (policy dvpf, vanilla
/// or demonstration (the demonstrated path itself, seed 0), demo the 0-based index in the order
/// given, t the step index).
void write_rollout_csv_header(std::ostream& out);
void write_rollout_csv_rows(std::ostream& out, std::string_view policy, std::size_t demo, int seed,
                            std::span<const core::State4> states);
/// "dvpf" or "vanilla".
std::string_view policy_kind_name(core::PolicyKind kind);

/// `{"table2": {"dvpf": {"deviation": d, "max_accel": a}, "vanilla": {"deviation": d,
/// "max_accel": a}}, "rollouts": n, "demonstrations": m, "seeds": s, "deviation_metric":
/// "to_path" | "symmetric" | "time_aligned", "coverage": {"dvpf": c, "vanilla": c},
/// "metrics": {"dvpf": M, "vanilla": M, "demonstrations": [D, ...]}}`: n rollouts per policy
/// (m demonstrations times s seeds); coverage is PolicyMetrics::coverage. M holds the means of
/// core::MetricMeans over all rollouts ("progress", "symmetric_deviation", "stuck_fraction",
/// "takeoff", "landing" (rates; null when no demonstration has one), "to_path_deviation",
/// "coverage", "max_accel", "rollouts") and "per_demo": the same per demonstration with its
/// "demo" name. D describes each demonstration itself (the reference a sceptic compares to):
/// "name", "arc_length_m", "stuck_fraction", "takeoff", "landing" (whether it has them).
/// `demos` (optional, the demonstrations evaluated) gives the names and D; without them the
/// names are "demo 0", ... and D is empty.
void write_table2_json(std::ostream& out, const core::Table2& table, std::size_t demonstrations,
                       const EvaluateJobOptions& options,
                       std::span<const core::Demonstration> demos = {});

/// The metrics per policy and demonstration as an aligned text table (one row per policy and
/// demonstration, then one per policy over all), the columns of write_table2_json's "metrics".
std::string format_path_metrics(const core::Table2& table,
                                std::span<const core::Demonstration> demos);

}  // namespace dvpf::learner
