#include "dvpf/learner/transition_job.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "dvpf/core/action_basis.hpp"
#include "dvpf/core/lattice.hpp"
#include "dvpf/io/json.hpp"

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
  char buf[512];
  out << "Learned model beside the baselines on the " << title << " (" << c.learned.samples
      << " scored steps, " << c.learned.table1_moving.samples << " moving, "
      << c.learned.steady_samples << " steady)\n";
  out << "model     cos all  cos moving  rmse m/s  rmse rel  loglik    track m   "
         "rmse steady  loglik steady\n";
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
    char a[32], b[32], r[32], rr[32], l[32], tr[32], rs[32], ls[32];
    cell(s->table1.samples ? s->table1.all : kNaN, "%.4f", a, sizeof(a));
    cell(s->table1_moving.samples ? s->table1_moving.all : kNaN, "%.4f", b, sizeof(b));
    cell(s->velocity_rmse_mps, "%.4f", r, sizeof(r));
    cell(s->velocity_rmse_relative, "%.4f", rr, sizeof(rr));
    cell(s->log_likelihood, "%.4f", l, sizeof(l));
    cell(s->tracking_error_m, "%.4f", tr, sizeof(tr));
    cell(s->velocity_rmse_steady_mps, "%.4f", rs, sizeof(rs));
    cell(s->log_likelihood_steady, "%.4f", ls, sizeof(ls));
    std::snprintf(buf, sizeof(buf), "%-9s %7s  %10s  %8s  %8s  %8s  %8s  %11s  %13s\n", name, a, b,
                  r, rr, l, tr, rs, ls);
    out << buf;
  }
  return out.str();
}

namespace {

// Table 1 with null for an action (or "all") without samples.
io::Json table1_json(const core::Table1& t) {
  io::Json j;
  for (std::size_t a = 0; a < core::kNumActions; ++a) {
    j[std::string(core::kActionNames[a])] = t.count[a] == 0 ? io::Json() : io::Json(t.cosine[a]);
  }
  j["all"] = t.samples == 0 ? io::Json() : io::Json(t.all);
  return j;
}

io::Json score_json(const core::TransitionScore& s) {
  return {{"cosine_all", s.table1.samples ? s.table1.all : kNaN},
          {"cosine_moving", s.table1_moving.samples ? s.table1_moving.all : kNaN},
          {"velocity_rmse_mps", s.velocity_rmse_mps},
          {"velocity_rmse_relative", s.velocity_rmse_relative},
          {"log_likelihood", s.log_likelihood},
          {"tracking_error_m", s.tracking_error_m},
          {"velocity_rmse_steady_mps", s.velocity_rmse_steady_mps},
          {"log_likelihood_steady", s.log_likelihood_steady},
          {"table1", table1_json(s.table1)},
          {"table1_moving", table1_json(s.table1_moving)}};
}

io::Json comparison_json(const core::TransitionComparison& c) {
  return {{"learned", score_json(c.learned)},
          {"nominal", score_json(c.nominal)},
          {"linear", score_json(c.linear)},
          {"samples", c.learned.samples},
          {"moving_samples", c.learned.table1_moving.samples},
          {"steady_samples", c.learned.steady_samples},
          {"tracking_steps", c.learned.tracking_steps}};
}

}  // namespace

void write_metrics_json(std::ostream& out, const TransitionJobResult& r,
                        const io::DvpfConfig& config) {
  const core::Table1& t = r.table1;
  io::Json j;
  j["table1"] = table1_json(t);
  j["samples"] = t.samples;
  for (std::size_t a = 0; a < core::kNumActions; ++a) {
    j["counts"][std::string(core::kActionNames[a])] = t.count[a];
  }
  j["training_samples"] = r.training_samples;
  j["skipped_samples"] = r.skipped_samples;
  j["clamped_states"] = r.clamped_states;
  j["final_loss"] = r.final_loss;
  j["dt_s"] = config.dt_s;
  j["epochs"] = config.training.epochs;
  j["speed_scaled"] = r.model.speed_scaled;
  j["seed"] = config.training.seed;
  const auto axis = [](const core::AxisSpec& a) {
    return io::Json{{"min_m", a.min_m}, {"max_m", a.max_m}, {"bins", a.bins}};
  };
  j["lattice"] = {{"x", axis(config.lattice.x)},
                  {"y", axis(config.lattice.y)},
                  {"z", axis(config.lattice.z)},
                  {"yaw_bins", config.lattice.yaw_bins}};
  if (r.train) j["table1_moving"] = table1_json(r.train->learned.table1_moving);
  j["moving_speed_mps"] = metrics_options(config).steps.moving_speed_mps;
  j["steady_s"] = metrics_options(config).steps.steady_s;
  j["likelihood_weight"] = config.training.likelihood_weight;
  j["moment_weight"] = config.training.moment_weight;
  j["commanded_actions"] = r.commanded_actions;
  j["warnings"] = io::Json::array();
  if (!r.commanded_actions) {
    j["warnings"].push_back(
        "actions are executed velocities (no commanded velocity in the "
        "demonstrations): Table 1's cosine is not evidence of learning");
  }
  const auto& w = r.linear.matrix();
  j["linear_map"] = io::Json::array();
  for (int row = 0; row < 4; ++row) {
    io::Json& cols = j["linear_map"].emplace_back(io::Json::array());
    for (int col = 0; col < 5; ++col) cols.push_back(w(row, col));
  }
  if (r.train) j["train"] = comparison_json(*r.train);
  if (r.eval) j["eval"] = comparison_json(*r.eval);
  out << io::json_text(std::move(j));
}

}  // namespace dvpf::learner
