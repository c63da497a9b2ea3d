// `dvpf_learn evaluate`: rolls the DVPF and the vanilla policy of a DVPF-POLICY file out from
// start states near each demonstration's start, prints paper Table 2 and writes it as JSON.
#include <iostream>
#include <sstream>
#include <vector>

#include "dvpf/core/rollout.hpp"
#include "dvpf/io/args.hpp"
#include "dvpf/io/atomic_file.hpp"
#include "dvpf/io/log.hpp"
#include "dvpf/io/policy_file.hpp"
#include "dvpf/io/progress.hpp"
#include "dvpf/learner/evaluate_job.hpp"
#include "dvpf/learner/job_options.hpp"
#include "subcommands.hpp"

namespace dvpf::learner {
namespace {

int run_evaluate(std::span<const std::string> args) {
  std::vector<std::string> demo_paths;
  std::string policy_path, json_path, rollouts_path, domain = "kinematic point";
  EvaluateJobOptions options;
  EvaluateJobOptions parsed;  // the table's flags land here; apply_flags copies what was given
  io::ArgParser p(
      "dvpf_learn evaluate",
      "Rolls out the DVPF policy and the vanilla QMDP-RCNN baseline of a DVPF-POLICY\n"
      "file on a kinematic point plant (bounded by the lattice) from start states near\n"
      "each demonstration's start (several seeds, the same starts for both), and\n"
      "prints paper Table 2: trajectory deviation (mean distance of the rollout to\n"
      "the demonstrated path) and maximum acceleration (per step^2), both divided by\n"
      "the lattice diagonal. Beside it, per policy and per demonstration: progress\n"
      "(fraction of the demonstrated path's arc length flown along it, in order),\n"
      "symmetric deviation (mean of rollout -> path and path -> rollout, / diagonal),\n"
      "stuck fraction (2 s windows with net displacement < 0.3 m), and the share of\n"
      "rollouts that reproduce the demonstrated take-off and landing.");
  p.list("--demos", "FILE|BAG",
         "demonstration CSV files or dvpf_bag folders BAG[:POSE_TOPIC[,COMMAND_TOPIC]] "
         "(resampled to the policy's dt_s; see dvpf/learner/demo_source.hpp)",
         &demo_paths)
      .required();
  p.option("--policy", "POLICY", "DVPF-POLICY file (dvpf_learn reward)", &policy_path).required();
  p.option("--json", "METRICS", "Table 2 JSON file to write", &json_path).required();
  p.option("--rollouts-csv", "FILE",
           "also write every rollout and the demonstrated paths as CSV "
           "(policy,demo,seed,t,x,y,z,yaw; policy dvpf, vanilla or demonstration)",
           &rollouts_path);
  add_flags(p, evaluate_options(), &parsed);
  p.custom("--deviation", "METRIC",
           "to_path (default: rollout -> demonstrated path), symmetric or time_aligned",
           [&](const std::string& v) {
             if (v == "to_path") {
               options.rollout.deviation = core::DeviationMetric::kToPath;
             } else if (v == "symmetric") {
               options.rollout.deviation = core::DeviationMetric::kSymmetric;
             } else if (v == "time_aligned") {
               options.rollout.deviation = core::DeviationMetric::kTimeAligned;
             } else {
               throw io::UsageError("--deviation: '" + v +
                                    "': must be to_path, symmetric or time_aligned");
             }
           });
  double vanilla_speed = 0.0;
  std::string vanilla_belief;
  p.option("--vanilla-speed", "S",
           "override the policy's vanilla command speed (scaled L1: 1 = one lattice cell per "
           "step; <= 0: the demonstrations' mean speed)",
           &vanilla_speed);
  p.custom(
      "--vanilla-belief", "KIND",
      "override the policy's vanilla belief: nearest (the nearest lattice cell, discrete "
      "states) or memberships (multilinear, as DVPF)",
      [&](const std::string& v) {
        if (v != "nearest" && v != "memberships")
          throw io::UsageError("--vanilla-belief: '" + v + "': must be nearest or memberships");
        vanilla_belief = v;
      });
  p.option("--domain", "NAME", "row label of Table 2 (default 'kinematic point')", &domain);
  io::add_log_level_option(p);
  if (!p.parse(args)) {
    std::cout << p.help();
    return 0;
  }
  apply_flags(p, evaluate_options(), parsed, &options);

  io::PolicyBundle policy = io::load_policy(policy_path);
  if (p.given("--vanilla-speed")) policy.options.vanilla_scaled_speed = vanilla_speed;
  if (!vanilla_belief.empty()) policy.options.vanilla_nearest_cell = vanilla_belief == "nearest";
  io::log_info("policy ", policy_path, ": lattice ",
               core::Lattice(policy.dynamics.lattice).describe(), ", dt ", policy.dynamics.dt_s,
               " s, temperature ", policy.options.temperature);
  const std::vector<core::Demonstration> demos =
      load_demos(demo_paths, policy.dynamics.dt_s, io::CommandSampling::kZeroOrderHold);
  const double t0 = io::steady_now_s();
  std::ostringstream rollouts;
  Table2RolloutObserver observer;
  if (!rollouts_path.empty()) {
    write_rollout_csv_header(rollouts);
    observer = [&rollouts](core::PolicyKind kind, std::size_t demo, int seed_index,
                           std::span<const core::State4> states) {
      write_rollout_csv_rows(rollouts, policy_kind_name(kind), demo, seed_index, states);
    };
    for (std::size_t i = 0; i < demos.size(); ++i)
      write_rollout_csv_rows(rollouts, "demonstration", i, 0, demos[i].state);
  }
  const core::Table2 table = evaluate_table2(policy, demos, options, observer);
  io::log_info(table.dvpf.rollouts, " rollouts per policy in ", io::steady_now_s() - t0, " s");
  std::ostringstream json;
  write_table2_json(json, table, demos.size(), options, demos);
  io::write_file_atomic(json_path, json.str());
  io::log_info("wrote metrics ", json_path);
  if (!rollouts_path.empty()) {
    io::write_file_atomic(rollouts_path, rollouts.str());
    io::log_info("wrote rollouts ", rollouts_path);
  }
  std::cout << core::format_table2(table, domain) << "\n" << format_path_metrics(table, demos);
  return 0;
}

}  // namespace

io::Subcommand evaluate_subcommand() {
  return {"evaluate", "roll out DVPF and vanilla policies, print Table 2", run_evaluate};
}

}  // namespace dvpf::learner
