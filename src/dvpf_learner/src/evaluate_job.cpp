#include "dvpf/learner/evaluate_job.hpp"

#include <cstdio>
#include <stdexcept>

#include "dvpf/core/lattice.hpp"
#include "dvpf/io/json_writer.hpp"
#include "dvpf/learner/reward_job.hpp"

namespace dvpf::learner {

core::RolloutOptions EvaluateJobOptions::default_rollout_options() {
  core::RolloutOptions o;
  o.seeds = 5;
  o.start_noise_m = 0.05;
  o.start_noise_yaw_rad = 0.05;
  o.seed = 1;
  o.deviation = core::DeviationMetric::kToPath;
  return o;
}

core::Table2 evaluate_table2(const io::PolicyBundle& policy,
                             std::span<const core::Demonstration> demos,
                             const EvaluateJobOptions& options,
                             const Table2RolloutObserver& observer) {
  if (demos.empty()) throw std::invalid_argument("evaluate_table2: no demonstrations");
  check_demo_steps(demos, policy.dynamics.dt_s);
  const core::Lattice lattice(policy.dynamics.lattice);
  core::RolloutOptions ro = options.rollout;
  ro.dt_s = policy.dynamics.dt_s;
  core::Table2 t;
  for (core::PolicyKind kind : {core::PolicyKind::kDvpf, core::PolicyKind::kVanilla}) {
    core::VectorPolicyField field = policy.field(kind);
    core::KinematicPlant plant(options.plant_lag_s);
    if (options.bounded) plant.set_bounds(lattice);
    core::RolloutObserver seen;
    if (observer) {
      seen = [&observer, kind](std::size_t demo, int seed, std::span<const core::State4> states) {
        observer(kind, demo, seed, states);
      };
    }
    const core::PolicyMetrics m = core::evaluate_policy(lattice, field, plant, demos, ro, seen);
    (kind == core::PolicyKind::kDvpf ? t.dvpf : t.vanilla) = m;
  }
  return t;
}

void write_rollout_csv_header(std::ostream& out) { out << "policy,demo,seed,t,x,y,z,yaw\n"; }

std::string_view policy_kind_name(core::PolicyKind kind) {
  return kind == core::PolicyKind::kDvpf ? "dvpf" : "vanilla";
}

void write_rollout_csv_rows(std::ostream& out, std::string_view policy, std::size_t demo, int seed,
                            std::span<const core::State4> states) {
  char buf[128];
  for (std::size_t t = 0; t < states.size(); ++t) {
    const core::State4& s = states[t];
    std::snprintf(buf, sizeof buf, ",%zu,%d,%zu,%.6f,%.6f,%.6f,%.6f\n", demo, seed, t, s[0], s[1],
                  s[2], s[3]);
    out << policy << buf;
  }
}

void write_table2_json(std::ostream& out, const core::Table2& t, std::size_t demonstrations,
                       const EvaluateJobOptions& options) {
  io::JsonWriter j(out);
  j.begin_object();
  j.key("table2").begin_object();
  for (const auto& [name, m] : {std::pair{"dvpf", &t.dvpf}, {"vanilla", &t.vanilla}}) {
    j.key(name).begin_object();
    j.key("deviation").value(m->deviation).key("max_accel").value(m->max_accel);
    j.end_object();
  }
  j.end_object();
  j.key("rollouts").value(static_cast<std::uint64_t>(t.dvpf.rollouts));
  j.key("demonstrations").value(static_cast<std::uint64_t>(demonstrations));
  j.key("seeds").value(options.rollout.seeds);
  const char* metric = "to_path";
  if (options.rollout.deviation == core::DeviationMetric::kSymmetric) metric = "symmetric";
  if (options.rollout.deviation == core::DeviationMetric::kTimeAligned) metric = "time_aligned";
  j.key("deviation_metric").value(metric);
  // Outside "table2" so that object keeps the exact shape.
  j.key("coverage").begin_object();
  j.key("dvpf").value(t.dvpf.coverage).key("vanilla").value(t.vanilla.coverage);
  j.end_object();
  j.end_object();
}

}  // namespace dvpf::learner
