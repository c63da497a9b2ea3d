#include "dvpf/learner/transition_job.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "dvpf/core/action_basis.hpp"
#include "dvpf/core/lattice.hpp"
#include "dvpf/io/json_writer.hpp"

namespace dvpf::learner {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void require_dt(std::span<const core::Demonstration> demos, const io::DvpfConfig& config) {
  for (const core::Demonstration& d : demos) {
    if (std::abs(d.dt_s - config.dt_s) > 1e-12 * config.dt_s) {
      std::ostringstream msg;
      msg << "demonstration '" << d.name << "' has dt_s " << d.dt_s << ", the config "
          << config.dt_s;
      throw std::invalid_argument(msg.str());
    }
  }
}

}  // namespace

core::TransitionMetricsOptions metrics_options(const io::DvpfConfig& config) {
  const core::Lattice lattice(config.lattice);
  core::TransitionMetricsOptions o;
  o.steps.min_speed_mps = config.min_speed_mps;
  o.steps.min_yaw_rate_radps = config.min_yaw_rate_radps;
  o.observation = core::ObservationModel::from_lattice(lattice, config.observation_sigma_fraction);
  return o;
}

core::TransitionComparison score_transitions(const TransitionJobResult& result,
                                             std::span<const core::Demonstration> demos,
                                             const io::DvpfConfig& config) {
  require_dt(demos, config);
  const core::Lattice lattice(result.model.lattice);
  const core::ActionBasis basis(result.model.scale);
  return core::compare_transition_models(lattice, basis, result.model.transition,
                                         result.model.speed_scaled, result.linear, demos,
                                         metrics_options(config));
}

std::string executed_action_warning(std::span<const core::Demonstration> demos) {
  std::size_t executed = 0;
  std::string first;
  for (const core::Demonstration& d : demos) {
    if (!d.commanded) {
      if (executed++ == 0) first = d.name;
    }
  }
  if (executed == 0) return "";
  std::ostringstream msg;
  msg << executed << " of " << demos.size() << " demonstrations (first: '" << first
      << "') carry no commanded velocity: their actions are the executed velocity, so the "
         "expected velocity points along the executed one by construction and Table 1's "
         "cosine is not evidence of learning";
  return msg.str();
}

TransitionJobResult learn_transitions(
    std::span<const core::Demonstration> demos, const io::DvpfConfig& config,
    const std::function<void(const core::TransitionEpochReport&)>& progress) {
  require_dt(demos, config);
  const core::Lattice lattice(config.lattice);
  TransitionJobResult r;
  r.model.lattice = config.lattice;
  r.model.dt_s = config.dt_s;
  r.model.scale = core::ActionScale::from_lattice(lattice, config.dt_s);
  const core::ActionBasis basis(r.model.scale);
  // Samples per demonstration, so each can be matched with its action and near-zero actions
  // dropped (see DvpfConfig::min_speed_mps).
  std::vector<core::TransitionSample> samples;
  for (const core::Demonstration& d : demos) {
    const core::SampleSet one =
        core::make_transition_samples(lattice, basis, {&d, 1}, config.training.speed_scaled);
    r.clamped_states += one.clamped_states;
    for (std::size_t t = 0; t < one.samples.size(); ++t) {
      const core::Velocity4& a = d.action[t];
      if (a.head<3>().norm() < config.min_speed_mps && std::abs(a[3]) < config.min_yaw_rate_radps) {
        ++r.skipped_samples;
        continue;
      }
      samples.push_back(one.samples[t]);
    }
  }
  if (samples.empty()) {
    throw std::invalid_argument(
        "no training samples: demonstrations shorter than 2 steps or all actions near zero");
  }
  r.training_samples = samples.size();
  r.final_loss = std::numeric_limits<double>::quiet_NaN();
  r.model.transition = core::train_transition_model(lattice, samples, config.training,
                                                    [&](const core::TransitionEpochReport& e) {
                                                      r.final_loss = e.mean_loss;
                                                      if (progress) progress(e);
                                                    });
  r.model.speed_scaled = config.training.speed_scaled;
  r.table1 =
      core::evaluate_table1(lattice, basis, r.model.transition, demos, 0.05, r.model.speed_scaled);
  for (const core::Demonstration& d : demos)
    r.commanded_actions = r.commanded_actions && d.commanded;
  r.linear = core::LinearVelocityMap::fit(demos, metrics_options(config).steps);
  return r;
}

std::string format_table1(const core::Table1& t) {
  std::ostringstream out;
  char buf[64];
  out << "Table 1: cosine similarity between expected (learned) and executed velocity, x y z\n";
  out << "          ";
  for (const auto name : core::kActionNames) {
    std::snprintf(buf, sizeof(buf), "%8s", std::string(name).c_str());
    out << buf;
  }
  out << "     all\n";
  out << "cosine    ";
  for (std::size_t j = 0; j < core::kNumActions; ++j) {
    if (t.count[j] == 0) {
      std::snprintf(buf, sizeof(buf), "%8s", "-");
    } else {
      std::snprintf(buf, sizeof(buf), "%8.4f", t.cosine[j]);
    }
    out << buf;
  }
  if (t.samples == 0) {
    std::snprintf(buf, sizeof(buf), "%8s", "-");
  } else {
    std::snprintf(buf, sizeof(buf), "%8.4f", t.all);
  }
  out << buf << "\nsamples   ";
  for (std::size_t j = 0; j < core::kNumActions; ++j) {
    std::snprintf(buf, sizeof(buf), "%8zu", t.count[j]);
    out << buf;
  }
  std::snprintf(buf, sizeof(buf), "%8zu", t.samples);
  out << buf << '\n';
  return out.str();
}

std::string format_comparison(const core::TransitionComparison& c, const std::string& title) {
  std::ostringstream out;
  char buf[256];
  out << "Learned model beside the baselines on the " << title << " (" << c.learned.samples
      << " scored steps, " << c.learned.table1_moving.samples << " moving)\n";
  out << "model     cos all  cos moving  rmse m/s  rmse rel  loglik    track m\n";
  const auto cell = [](double v, const char* fmt, char* b, std::size_t n) {
    if (std::isfinite(v)) {
      std::snprintf(b, n, fmt, v);
    } else {
      std::snprintf(b, n, "%s", "-");
    }
  };
  const std::pair<const char*, const core::TransitionScore*> rows[] = {
      {"learned", &c.learned}, {"nominal", &c.nominal}, {"linear", &c.linear}};
  for (const auto& [name, s] : rows) {
    char a[32], b[32], r[32], rr[32], l[32], tr[32];
    cell(s->table1.samples ? s->table1.all : kNaN, "%.4f", a, sizeof(a));
    cell(s->table1_moving.samples ? s->table1_moving.all : kNaN, "%.4f", b, sizeof(b));
    cell(s->velocity_rmse_mps, "%.4f", r, sizeof(r));
    cell(s->velocity_rmse_relative, "%.4f", rr, sizeof(rr));
    cell(s->log_likelihood, "%.4f", l, sizeof(l));
    cell(s->tracking_error_m, "%.4f", tr, sizeof(tr));
    std::snprintf(buf, sizeof(buf), "%-9s %7s  %10s  %8s  %8s  %8s  %8s\n", name, a, b, r, rr, l,
                  tr);
    out << buf;
  }
  return out.str();
}

namespace {

void write_table1(io::JsonWriter& j, const char* key, const core::Table1& t) {
  j.key(key).begin_object();
  for (std::size_t a = 0; a < core::kNumActions; ++a) {
    j.key(core::kActionNames[a]);
    if (t.count[a] == 0) {
      j.null();
    } else {
      j.value(t.cosine[a]);
    }
  }
  j.key("all");
  if (t.samples == 0) {
    j.null();
  } else {
    j.value(t.all);
  }
  j.end_object();
}

void write_number(io::JsonWriter& j, const char* key, double v) {
  j.key(key);
  if (std::isfinite(v)) {
    j.value(v);
  } else {
    j.null();
  }
}

void write_score(io::JsonWriter& j, const char* key, const core::TransitionScore& s) {
  j.key(key).begin_object();
  write_number(j, "cosine_all", s.table1.samples ? s.table1.all : kNaN);
  write_number(j, "cosine_moving", s.table1_moving.samples ? s.table1_moving.all : kNaN);
  write_number(j, "velocity_rmse_mps", s.velocity_rmse_mps);
  write_number(j, "velocity_rmse_relative", s.velocity_rmse_relative);
  write_number(j, "log_likelihood", s.log_likelihood);
  write_number(j, "tracking_error_m", s.tracking_error_m);
  write_table1(j, "table1", s.table1);
  write_table1(j, "table1_moving", s.table1_moving);
  j.end_object();
}

void write_comparison(io::JsonWriter& j, const char* key, const core::TransitionComparison& c) {
  j.key(key).begin_object();
  write_score(j, "learned", c.learned);
  write_score(j, "nominal", c.nominal);
  write_score(j, "linear", c.linear);
  j.key("samples").value(static_cast<std::uint64_t>(c.learned.samples));
  j.key("moving_samples").value(static_cast<std::uint64_t>(c.learned.table1_moving.samples));
  j.key("tracking_steps").value(static_cast<std::uint64_t>(c.learned.tracking_steps));
  j.end_object();
}

}  // namespace

void write_metrics_json(std::ostream& out, const TransitionJobResult& r,
                        const io::DvpfConfig& config) {
  io::JsonWriter j(out);
  const core::Table1& t = r.table1;
  j.begin_object();
  write_table1(j, "table1", t);
  j.key("samples").value(static_cast<std::uint64_t>(t.samples));
  j.key("counts").begin_object();
  for (std::size_t a = 0; a < core::kNumActions; ++a) {
    j.key(core::kActionNames[a]).value(static_cast<std::uint64_t>(t.count[a]));
  }
  j.end_object();
  j.key("training_samples").value(static_cast<std::uint64_t>(r.training_samples));
  j.key("skipped_samples").value(static_cast<std::uint64_t>(r.skipped_samples));
  j.key("clamped_states").value(static_cast<std::uint64_t>(r.clamped_states));
  j.key("final_loss").value(r.final_loss);
  j.key("dt_s").value(config.dt_s);
  j.key("epochs").value(config.training.epochs);
  j.key("speed_scaled").value(r.model.speed_scaled);
  j.key("seed").value(static_cast<std::uint64_t>(config.training.seed));
  const auto axis = [&](const char* name, const core::AxisSpec& a) {
    j.key(name).begin_object();
    j.key("min_m").value(a.min_m).key("max_m").value(a.max_m).key("bins").value(a.bins);
    j.end_object();
  };
  j.key("lattice").begin_object();
  axis("x", config.lattice.x);
  axis("y", config.lattice.y);
  axis("z", config.lattice.z);
  j.key("yaw_bins").value(config.lattice.yaw_bins);
  j.end_object();
  if (r.train) write_table1(j, "table1_moving", r.train->learned.table1_moving);
  j.key("moving_speed_mps").value(metrics_options(config).steps.moving_speed_mps);
  j.key("commanded_actions").value(r.commanded_actions);
  j.key("warnings").begin_array();
  if (!r.commanded_actions) {
    j.value(
        std::string("actions are executed velocities (no commanded velocity in the "
                    "demonstrations): Table 1's cosine is not evidence of learning"));
  }
  j.end_array();
  const auto& w = r.linear.matrix();
  j.key("linear_map").begin_array();
  for (int row = 0; row < 4; ++row) {
    j.begin_array();
    for (int col = 0; col < 5; ++col) j.value(w(row, col));
    j.end_array();
  }
  j.end_array();
  if (r.train) write_comparison(j, "train", *r.train);
  if (r.eval) write_comparison(j, "eval", *r.eval);
  j.end_object();
}

}  // namespace dvpf::learner
