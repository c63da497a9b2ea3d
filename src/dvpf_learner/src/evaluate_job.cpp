#include "dvpf/learner/evaluate_job.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "dvpf/core/lattice.hpp"
#include "dvpf/core/path_metrics.hpp"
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

namespace {

std::string demo_name(std::span<const core::Demonstration> demos, std::size_t i) {
  if (i < demos.size() && !demos[i].name.empty()) return demos[i].name;
  return "demo " + std::to_string(i);
}

void rate(io::JsonWriter& j, const char* key, double v) {
  j.key(key);
  if (std::isnan(v)) {
    j.null();
  } else {
    j.value(v);
  }
}

void means_json(io::JsonWriter& j, const core::MetricMeans& m) {
  j.key("progress").value(m.progress);
  j.key("symmetric_deviation").value(m.symmetric);
  j.key("stuck_fraction").value(m.stuck_fraction);
  rate(j, "takeoff", m.takeoff_rate);
  rate(j, "landing", m.landing_rate);
  j.key("to_path_deviation").value(m.to_path);
  j.key("coverage").value(m.coverage);
  j.key("max_accel").value(m.max_accel);
  j.key("rollouts").value(static_cast<std::uint64_t>(m.rollouts));
}

}  // namespace

void write_table2_json(std::ostream& out, const core::Table2& t, std::size_t demonstrations,
                       const EvaluateJobOptions& options,
                       std::span<const core::Demonstration> demos) {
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
  j.key("metrics").begin_object();
  for (const auto& [name, m] : {std::pair{"dvpf", &t.dvpf}, {"vanilla", &t.vanilla}}) {
    j.key(name).begin_object();
    means_json(j, *m);
    j.key("per_demo").begin_array();
    for (std::size_t i = 0; i < m->per_demo.size(); ++i) {
      j.begin_object();
      j.key("demo").value(demo_name(demos, i));
      means_json(j, m->per_demo[i]);
      j.end_object();
    }
    j.end_array();
    j.end_object();
  }
  j.key("demonstrations").begin_array();
  const core::PathMetricOptions& po = options.rollout.path;
  for (std::size_t i = 0; i < demos.size(); ++i) {
    const core::Demonstration& d = demos[i];
    j.begin_object();
    j.key("name").value(demo_name(demos, i));
    j.key("arc_length_m").value(d.state.empty() ? 0.0 : core::path_arc_length(d.state, po));
    j.key("stuck_fraction")
        .value(d.state.empty() ? 0.0 : core::stuck_fraction(d.state, d.dt_s, po));
    j.key("takeoff").value(core::has_takeoff(d.state, po));
    j.key("landing").value(core::has_landing(d.state, po));
    j.end_object();
  }
  j.end_array();
  j.end_object();
  j.end_object();
}

std::string format_path_metrics(const core::Table2& t, std::span<const core::Demonstration> demos) {
  std::string out;
  char buf[256];
  std::snprintf(buf, sizeof buf, "%-8s %-24s %9s %9s %7s %8s %8s %9s %9s\n", "policy", "demo",
                "progress", "sym.dev", "stuck", "takeoff", "landing", "dev(pap)", "max acc");
  out += buf;
  const auto pct = [](double v) {
    char b[16];
    if (std::isnan(v)) return std::string("-");
    std::snprintf(b, sizeof b, "%.0f%%", 100.0 * v);
    return std::string(b);
  };
  const auto row = [&](const char* policy, const std::string& demo, const core::MetricMeans& m) {
    std::snprintf(buf, sizeof buf, "%-8s %-24.24s %8.1f%% %9.4f %6.0f%% %8s %8s %9.4f %9.4f\n",
                  policy, demo.c_str(), 100.0 * m.progress, m.symmetric, 100.0 * m.stuck_fraction,
                  pct(m.takeoff_rate).c_str(), pct(m.landing_rate).c_str(), m.to_path, m.max_accel);
    out += buf;
  };
  for (const auto& [name, m] : {std::pair{"dvpf", &t.dvpf}, {"vanilla", &t.vanilla}}) {
    for (std::size_t i = 0; i < m->per_demo.size(); ++i)
      row(name, demo_name(demos, i), m->per_demo[i]);
    row(name, "(all)", *m);
  }
  return out;
}

}  // namespace dvpf::learner
