#include "dvpf/learner/evaluate_job.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "dvpf/core/lattice.hpp"
#include "dvpf/core/path_metrics.hpp"
#include "dvpf/io/json.hpp"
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

io::Json means_json(const core::MetricMeans& m) {
  return {{"progress", m.progress},
          {"symmetric_deviation", m.symmetric},
          {"stuck_fraction", m.stuck_fraction},
          {"takeoff", m.takeoff_rate},
          {"landing", m.landing_rate},
          {"to_path_deviation", m.to_path},
          {"coverage", m.coverage},
          {"max_accel", m.max_accel},
          {"rollouts", m.rollouts}};
}

}  // namespace

void write_table2_json(std::ostream& out, const core::Table2& t, std::size_t demonstrations,
                       const EvaluateJobOptions& options,
                       std::span<const core::Demonstration> demos) {
  io::Json j;
  for (const auto& [name, m] : {std::pair{"dvpf", &t.dvpf}, {"vanilla", &t.vanilla}}) {
    j["table2"][name] = {{"deviation", m->deviation}, {"max_accel", m->max_accel}};
  }
  j["rollouts"] = t.dvpf.rollouts;
  j["demonstrations"] = demonstrations;
  j["seeds"] = options.rollout.seeds;
  const char* metric = "to_path";
  if (options.rollout.deviation == core::DeviationMetric::kSymmetric) metric = "symmetric";
  if (options.rollout.deviation == core::DeviationMetric::kTimeAligned) metric = "time_aligned";
  j["deviation_metric"] = metric;
  // Outside "table2" so that object keeps the exact shape.
  j["coverage"] = {{"dvpf", t.dvpf.coverage}, {"vanilla", t.vanilla.coverage}};
  for (const auto& [name, m] : {std::pair{"dvpf", &t.dvpf}, {"vanilla", &t.vanilla}}) {
    io::Json& p = j["metrics"][name];
    p = means_json(*m);
    p["per_demo"] = io::Json::array();
    for (std::size_t i = 0; i < m->per_demo.size(); ++i) {
      io::Json d = {{"demo", demo_name(demos, i)}};
      d.update(means_json(m->per_demo[i]));
      p["per_demo"].push_back(std::move(d));
    }
  }
  io::Json& shown = j["metrics"]["demonstrations"] = io::Json::array();
  const core::PathMetricOptions& po = options.rollout.path;
  for (std::size_t i = 0; i < demos.size(); ++i) {
    const core::Demonstration& d = demos[i];
    shown.push_back(
        {{"name", demo_name(demos, i)},
         {"arc_length_m", d.state.empty() ? 0.0 : core::path_arc_length(d.state, po)},
         {"stuck_fraction", d.state.empty() ? 0.0 : core::stuck_fraction(d.state, d.dt_s, po)},
         {"takeoff", core::has_takeoff(d.state, po)},
         {"landing", core::has_landing(d.state, po)}});
  }
  out << io::json_text(std::move(j));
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
