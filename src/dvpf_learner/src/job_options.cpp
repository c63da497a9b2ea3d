#include "dvpf/learner/job_options.hpp"

#include <cmath>
#include <stdexcept>

#include "dvpf/core/step_selection.hpp"

namespace dvpf::learner {
namespace {

std::string non_negative(double v) { return v >= 0.0 ? "" : "must be >= 0"; }
std::string at_least_one(double v) { return v >= 1.0 ? "" : "must be >= 1"; }
std::string positive(double v) { return v > 0.0 ? "" : "must be > 0"; }
std::string discount(double v) { return v >= 0.0 && v < 1.0 ? "" : "must be in [0, 1)"; }
std::string limit(double v) {
  return v >= 0.0 && std::isfinite(v) ? "" : "must be finite and >= 0 (0: no limit)";
}
// The core's own check of the step selection's speed threshold (its words).
std::string window_speed(double v) {
  core::StepSelection s;
  s.min_window_speed_mps = v;
  try {
    s.validate();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

using R = RewardJobOptions;
using E = EvaluateJobOptions;
using C = io::DvpfConfig;
constexpr unsigned kCliYaml = kCommandLine | kYamlParams;
constexpr unsigned kCliRequest = kCommandLine | kRequest;

const JobOption<R> kReward[] = {
    {"epochs", "--epochs", "N", "training epochs of each policy",
     +[](R& o) -> int& { return o.train.epochs; }, non_negative},
    {"seed", "--seed", "N", "seed of the chunk shuffling",
     +[](R& o) -> std::uint64_t& { return o.train.seed; }},
    {"temperature", "--temperature", "T", "softmax temperature, training and run time",
     +[](R& o) -> double& { return o.train.temperature; }, positive},
    {"gamma", "--gamma", "G", "discount of value iteration in [0, 1)",
     +[](R& o) -> double& { return o.train.vi.gamma; }, discount},
    {"learning_rate", "--lr", "RATE", "learning rate of the optimiser",
     +[](R& o) -> double& { return o.train.learning_rate; }, positive},
    {"min_speed_mps", "--min-speed", "MPS",
     "train only on steps whose net speed over the speed window is >= MPS (leaves out hovers; "
     "0: all steps)",
     +[](R& o) -> double& { return o.train.steps.min_window_speed_mps; }, window_speed},
    {"min_altitude_m", "--min-altitude", "M",
     "train only on steps with z >= M (below the floor, e.g. -1: all steps)",
     +[](R& o) -> double& { return o.train.steps.min_altitude_m; }},
    {"speed_window_s", "--speed-window", "S", "window of --min-speed in s",
     +[](R& o) -> double& { return o.train.steps.speed_window_s; }, non_negative, kCommandLine},
    {"soft_backup", "--soft-backup", "T",
     "soft (log-sum-exp) Bellman backup at temperature T in value iteration (0: V = max_a Q)",
     +[](R& o) -> double& { return o.train.vi.soft_temperature; }, non_negative, kCommandLine},
    {"forward_sweeps", "--forward-sweeps", "N", "fixed-point: VI sweeps before each update",
     +[](R& o) -> int& { return o.train.forward_sweeps; }, at_least_one, kCommandLine},
    {"adjoint_sweeps", "--adjoint-sweeps", "N", "fixed-point: adjoint iterations per update",
     +[](R& o) -> int& { return o.train.adjoint_sweeps; }, at_least_one, kCommandLine},
    {"visit_prior", "--visit-prior", "P",
     "fixed-point: the update of R(s, .) is the summed gradient / (belief mass at s + P) "
     "(0: no preconditioning)",
     +[](R& o) -> double& { return o.train.visit_prior; }, non_negative, kCommandLine},
    {"reward_decay", "--reward-decay", "D", "decoupled weight decay of R",
     +[](R& o) -> double& { return o.train.reward_decay; }, nullptr, kCommandLine},
    {"vanilla_speed", "--vanilla-speed", "S",
     "scaled L1 speed of the vanilla command (1: one lattice cell per step; <= 0: the "
     "demonstrations' mean speed)",
     +[](R& o) -> double& { return o.policy.vanilla_scaled_speed; }, nullptr, kCommandLine},
    {"vanilla_loop_max_m", "--vanilla-loop-max", "M",
     "cell-move: erase loops of the discretised demonstration spanning <= M metres on x, y "
     "and z (hover jitter; < 0: none)",
     +[](R& o) -> double& { return o.vanilla_loop_max_m; }, nullptr, kCommandLine},
};

const JobOption<R> kVehicleLimits[] = {
    {"max_speed_xy_mps", "--max-speed-xy", "MPS",
     "the vehicle's horizontal speed limit: the speed model is fitted on demonstrated actions "
     "shaped to the limits and every command of the field is shaped to them (the planner's "
     "rule; stored in the policy; 0: none)",
     +[](R& o) -> double& { return o.vehicle_limits.max_speed_xy_mps; }, limit},
    {"max_speed_z_mps", "--max-speed-z", "MPS", "the vehicle's vertical speed limit (0: none)",
     +[](R& o) -> double& { return o.vehicle_limits.max_speed_z_mps; }, limit},
    {"max_yaw_rate_radps", "--max-yaw-rate", "RADPS", "the vehicle's yaw-rate limit (0: none)",
     +[](R& o) -> double& { return o.vehicle_limits.max_yaw_rate_radps; }, limit},
    {"max_accel_mps2", nullptr, nullptr, "the vehicle's acceleration limit (0: none)",
     +[](R& o) -> double& { return o.vehicle_limits.max_accel_mps2; }, limit,
     kYamlParams | kRequest},
};

const JobOption<E> kEvaluate[] = {
    {"seeds", "--seeds", "N", "rollouts per demonstration",
     +[](E& o) -> int& { return o.rollout.seeds; }, at_least_one},
    {"seed", "--seed", "N", "seed of the start-state noise",
     +[](E& o) -> std::uint64_t& { return o.rollout.seed; }},
    {"start_noise_m", "--start-noise", "M", "start-state noise stddev on x, y, z in m",
     +[](E& o) -> double& { return o.rollout.start_noise_m; }, non_negative, kCliYaml},
    {"plant_lag_s", "--lag", "S", "first-order velocity lag of the plant in s",
     +[](E& o) -> double& { return o.plant_lag_s; }, non_negative, kCommandLine},
};

const JobOption<C> kTransition[] = {
    {"dt_s", "--dt", "S", "resampling / filter step in seconds",
     +[](C& o) -> double& { return o.dt_s; }, positive, kCliRequest},
    {"epochs", "--epochs", "N", "training epochs", +[](C& o) -> int& { return o.training.epochs; },
     non_negative, kCliRequest},
    {"seed", "--seed", "N", "seed of the initial kernels and the shuffling",
     +[](C& o) -> std::uint64_t& { return o.training.seed; }, nullptr, kCliRequest},
};

}  // namespace

std::span<const JobOption<RewardJobOptions>> reward_options() { return kReward; }
std::span<const JobOption<RewardJobOptions>> vehicle_limit_options() { return kVehicleLimits; }
std::span<const JobOption<EvaluateJobOptions>> evaluate_options() { return kEvaluate; }
std::span<const JobOption<io::DvpfConfig>> transition_options() { return kTransition; }

}  // namespace dvpf::learner
