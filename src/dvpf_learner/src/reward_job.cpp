#include "dvpf/learner/reward_job.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "dvpf/core/action_basis.hpp"
#include "dvpf/core/lattice.hpp"
#include "dvpf/core/step_selection.hpp"
#include "dvpf/io/json.hpp"

namespace dvpf::learner {

core::RewardTrainOptions RewardJobOptions::default_train_options() {
  core::RewardTrainOptions o;
  o.target = core::RewardTrainOptions::Target::kSoft;
  o.belief = core::RewardTrainOptions::BeliefSource::kMemberships;
  o.epochs = 20;
  // Plain SGD: sum_a dL/dR(s, a) = 0 for every step, so R(s, .) stays zero-mean per state and
  // no cell accumulates a positive offset (with Adam's per-entry moments it does, and value
  // iteration turns it into a sink that every rollout converges to).
  o.optimizer = core::RewardTrainOptions::Optimizer::kSgd;
  // gamma 0.9: value still pulls a rollout back onto the demonstrated path from ~10 cells,
  // while a strongly rewarded cell with a slow (high self-transition) action gains less
  // (V ~ R / (1 - gamma p_stay)). On the real circles 0.95 settles within one lap.
  o.vi.gamma = 0.9;
  // Stationary policies from moving steps only: hovers (net speed < 0.2 m/s over 1 s) and
  // steps within 0.3 m of the floor teach fixed points (see core::StepSelection).
  o.steps.min_window_speed_mps = 0.2;
  o.steps.speed_window_s = 1.0;
  o.steps.min_altitude_m = 0.3;
  return o;
}

core::PolicyOptions RewardJobOptions::default_policy_options() {
  core::PolicyOptions o;
  o.vanilla_scaled_speed = 0.0;
  return o;
}

void check_demo_steps(std::span<const core::Demonstration> demos, double dt_s) {
  for (const core::Demonstration& d : demos) {
    if (std::abs(d.dt_s - dt_s) > 1e-12 * dt_s) {
      std::ostringstream msg;
      msg << "demonstration '" << d.name << "' has dt_s " << d.dt_s << " s, the model " << dt_s
          << " s: resample it to the model's step";
      throw std::invalid_argument(msg.str());
    }
  }
}

LimitReport check_demo_limits(std::span<const core::Demonstration> demos,
                              const core::ActionBasis& basis, const core::StepSelection& selection,
                              const core::VehicleLimits& limits) {
  LimitReport r;
  const core::VehicleLimits xy{limits.max_speed_xy_mps, 0.0, 0.0, 0.0};
  const core::VehicleLimits z{0.0, limits.max_speed_z_mps, 0.0, 0.0};
  const core::VehicleLimits yaw{0.0, 0.0, limits.max_yaw_rate_radps, 0.0};
  for (const core::Demonstration& d : demos) {
    d.validate();
    const std::vector<bool> selected = core::select_steps(d, basis, selection);
    for (std::size_t t = 0; t < d.steps(); ++t) {
      if (!selected[t]) continue;
      const core::Velocity4& a = d.action[t];
      ++r.steps;
      r.over_limits += core::exceeds_limits(a, limits) ? 1 : 0;
      r.over_xy += core::exceeds_limits(a, xy) ? 1 : 0;
      r.over_z += core::exceeds_limits(a, z) ? 1 : 0;
      r.over_yaw_rate += core::exceeds_limits(a, yaw) ? 1 : 0;
      r.max_xy_mps = std::max(r.max_xy_mps, std::hypot(a[0], a[1]));
      r.max_z_mps = std::max(r.max_z_mps, std::abs(a[2]));
      r.max_yaw_rate_radps = std::max(r.max_yaw_rate_radps, std::abs(a[3]));
    }
  }
  return r;
}

namespace {

io::PolicyTables tables_of(const core::RewardLearner& learner) {
  const core::ValueIteration& vi = learner.planner();
  return {std::vector<float>(vi.reward().begin(), vi.reward().end()),
          std::vector<float>(vi.q().begin(), vi.q().end()),
          std::vector<float>(vi.value().begin(), vi.value().end())};
}

}  // namespace

RewardJobResult learn_rewards(std::span<const core::Demonstration> demos,
                              const core::DynamicsModel& model, const RewardJobOptions& options,
                              const RewardProgress& progress) {
  if (demos.empty()) throw std::invalid_argument("learn_rewards: no demonstrations");
  check_demo_steps(demos, model.dt_s);
  const core::Lattice lattice(model.lattice);
  const core::ActionBasis basis(model.scale);

  RewardJobResult r;
  r.demonstrations = demos.size();
  io::PolicyBundle& b = r.policy;
  b.dynamics = model;
  b.gamma = options.train.vi.gamma;
  b.options = options.policy;
  b.options.temperature = options.train.temperature;
  options.vehicle_limits.validate();
  b.options.limits = options.vehicle_limits;  // the field never commands beyond them
  r.limits = check_demo_limits(demos, basis, options.train.steps, options.vehicle_limits);
  if (options.vehicle_limits.any()) {
    // The speed model learns the speeds the vehicle can fly: each demonstrated action shaped
    // to the limits (the planner's rule), on the same selected steps.
    std::vector<core::Demonstration> shaped(demos.begin(), demos.end());
    for (core::Demonstration& d : shaped) {
      for (core::Velocity4& a : d.action)
        a = core::shape_to_limits(a, options.vehicle_limits).velocity;
    }
    b.speed = io::SpeedModelParts::from(core::SpeedModel::fit(
        lattice, basis, shaped, options.speed_prior_weight, options.train.steps));
  } else {
    b.speed = io::SpeedModelParts::from(core::SpeedModel::fit(
        lattice, basis, demos, options.speed_prior_weight, options.train.steps));
  }

  const auto train = [&](core::PolicyKind kind, const core::RewardTrainOptions& o,
                         std::vector<core::RewardEpochReport>& reports, std::size_t& samples,
                         double& final_loss) {
    core::RewardLearner learner(lattice, model.transition, basis, o);
    learner.add_demonstrations(demos);
    samples = learner.num_samples();
    if (samples == 0) {
      throw std::invalid_argument(
          "learn_rewards: no training step (demonstrations shorter than 2 steps or hovering)");
    }
    reports = learner.train([&](const core::RewardEpochReport& e) {
      if (progress) progress(kind, e);
    });
    final_loss = learner.mean_loss();
    return tables_of(learner);
  };

  b.dvpf = train(core::PolicyKind::kDvpf, options.train, r.dvpf_epochs, r.dvpf_samples,
                 r.dvpf_final_loss);
  core::RewardTrainOptions vanilla = options.train;
  if (options.vanilla_target == core::RewardTrainOptions::Target::kSoft) {
    throw std::invalid_argument("learn_rewards: the vanilla target must be one-hot");
  }
  vanilla.target = options.vanilla_target;
  if (options.vanilla_steps) {
    vanilla.steps = *options.vanilla_steps;
  } else if (options.vanilla_target == core::RewardTrainOptions::Target::kCellMove) {
    // The discretised demonstration has no hover or floor steps to leave out: a slow climb or
    // a hover is one move out of each cell, its jitter an erased loop (core::discretise).
    vanilla.steps.min_window_speed_mps = 0.0;
    vanilla.steps.min_altitude_m = -std::numeric_limits<double>::infinity();
  }
  vanilla.cell_move_loop_max_m = options.vanilla_loop_max_m;
  vanilla.belief = core::RewardTrainOptions::BeliefSource::kNearestCell;
  b.vanilla = train(core::PolicyKind::kVanilla, vanilla, r.vanilla_epochs, r.vanilla_samples,
                    r.vanilla_final_loss);
  return r;
}

void write_reward_metrics_json(std::ostream& out, const RewardJobResult& r,
                               const RewardJobOptions& options) {
  io::Json j;
  const auto policy = [&](const char* name, double final_loss, std::size_t samples,
                          const std::vector<core::RewardEpochReport>& epochs) {
    io::Json& p = j[name];
    p["final_loss"] = final_loss;
    p["samples"] = samples;
    p["epoch_loss"] = io::Json::array();
    for (const auto& e : epochs) p["epoch_loss"].push_back(e.mean_loss);
  };
  policy("dvpf", r.dvpf_final_loss, r.dvpf_samples, r.dvpf_epochs);
  policy("vanilla", r.vanilla_final_loss, r.vanilla_samples, r.vanilla_epochs);
  j["demonstrations"] = r.demonstrations;
  j["epochs"] = options.train.epochs;
  j["seed"] = options.train.seed;
  j["temperature"] = options.train.temperature;
  j["gamma"] = options.train.vi.gamma;
  j["learning_rate"] = options.train.learning_rate;
  j["gradient"] = options.train.gradient == core::RewardTrainOptions::Gradient::kFixedPoint
                      ? "fixed-point"
                      : "held-fixed";
  j["soft_backup"] = options.train.vi.soft_temperature;
  j["dt_s"] = r.policy.dynamics.dt_s;
  const core::LatticeSpec& l = r.policy.dynamics.lattice;
  const auto axis = [](const core::AxisSpec& a) {
    return io::Json{{"min_m", a.min_m}, {"max_m", a.max_m}, {"bins", a.bins}};
  };
  j["lattice"] = {{"x", axis(l.x)}, {"y", axis(l.y)}, {"z", axis(l.z)}, {"yaw_bins", l.yaw_bins}};
  const core::VehicleLimits& vl = options.vehicle_limits;
  const LimitReport& lr = r.limits;
  j["vehicle_limits"] = {{"max_speed_xy_mps", vl.max_speed_xy_mps},
                         {"max_speed_z_mps", vl.max_speed_z_mps},
                         {"max_yaw_rate_radps", vl.max_yaw_rate_radps},
                         {"max_accel_mps2", vl.max_accel_mps2},
                         {"steps", lr.steps},
                         {"over_limits", lr.over_limits},
                         {"fraction_over", lr.fraction_over()},
                         {"over_xy", lr.over_xy},
                         {"over_z", lr.over_z},
                         {"over_yaw_rate", lr.over_yaw_rate},
                         {"max_xy_mps", lr.max_xy_mps},
                         {"max_z_mps", lr.max_z_mps},
                         {"max_yaw_rate_radps_seen", lr.max_yaw_rate_radps}};
  out << io::json_text(std::move(j));
}

}  // namespace dvpf::learner
