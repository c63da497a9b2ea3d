// `dvpf_learn reward`: loads demonstration CSVs and a DVPF-TRANSITION model, learns the DVPF
// and the vanilla QMDP-RCNN rewards (Algorithm 1), saves both in one DVPF-POLICY file and
// writes the training metrics JSON.
#include <cmath>
#include <iostream>
#include <limits>
#include <sstream>
#include <utility>
#include <vector>

#include "dvpf/io/args.hpp"
#include "dvpf/io/atomic_file.hpp"
#include "dvpf/io/config.hpp"
#include "dvpf/io/demonstration_csv.hpp"
#include "dvpf/io/io_error.hpp"
#include "dvpf/io/log.hpp"
#include "dvpf/io/model_file.hpp"
#include "dvpf/io/policy_file.hpp"
#include "dvpf/io/progress.hpp"
#include "dvpf/io/stop_signal.hpp"
#include "dvpf/learner/demo_source.hpp"
#include "dvpf/learner/job_options.hpp"
#include "dvpf/learner/reward_job.hpp"
#include "subcommands.hpp"

namespace dvpf::learner {

void check_stop() {
  if (io::stop_requested()) throw io::StopRequested{io::stop_signal()};
}

std::vector<core::Demonstration> load_demos(const std::vector<std::string>& paths, double dt_s,
                                            io::CommandSampling sampling) {
  std::vector<core::Demonstration> demos;
  for (const std::string& path : paths) {
    check_stop();
    demos.push_back(load_demonstration(path, {dt_s, sampling}));
    io::log_info("loaded ", path, ": ", demos.back().steps(), " steps of ", dt_s, " s");
  }
  return demos;
}

namespace {

int run_reward(std::span<const std::string> args) {
  std::vector<std::string> demo_paths;
  std::string model_path, out_path, json_path, params_path;
  RewardJobOptions options;
  RewardJobOptions parsed;  // the table's flags land here; apply_flags copies what was given
  double cruise_band = 0.0;
  bool zero_mean = false, no_zero_mean = false;
  io::ArgParser p("dvpf_learn reward",
                  "Learns the reward R(s, a) of DVPF (soft targets beta(a_t), continuous field)\n"
                  "and of the vanilla QMDP-RCNN baseline (one-hot targets, discrete states) by\n"
                  "QMDP-RCNN backpropagation through value iteration (paper Algorithm 1), with\n"
                  "the transition model frozen. Saves both policies, the transition model and\n"
                  "the speed model in one DVPF-POLICY v1 file (see dvpf/io/policy_file.hpp).\n"
                  "The lattice and dt_s are the transition model's; --params may only repeat\n"
                  "them (a different lattice or dt_s is an error).");
  p.list("--demos", "FILE|BAG",
         "demonstration CSV files or dvpf_bag folders BAG[:POSE_TOPIC[,COMMAND_TOPIC]] "
         "(resampled to the model's dt_s; see dvpf/learner/demo_source.hpp)",
         &demo_paths)
      .required();
  p.option("--transition", "MODEL", "DVPF-TRANSITION model file (dvpf_learn transition)",
           &model_path)
      .required();
  p.option("--out", "POLICY", "policy file to write (DVPF-POLICY v1)", &out_path).required();
  p.option("--json", "METRICS", "metrics JSON file to write", &json_path).required();
  p.option("--params", "YAML",
           "DVPF config (lattice and dt_s checked against the model; "
           "demonstrations.command_sampling used)",
           &params_path);
  add_flags(p, reward_options(), &parsed);
  add_flags(p, vehicle_limit_options(), &parsed);
  p.custom("--optimizer", "NAME", "sgd, rmsprop or adam (default sgd)", [&](const std::string& v) {
    using O = core::RewardTrainOptions::Optimizer;
    if (v == "sgd") {
      options.train.optimizer = O::kSgd;
    } else if (v == "rmsprop") {
      options.train.optimizer = O::kRmsProp;
    } else if (v == "adam") {
      options.train.optimizer = O::kAdam;
    } else {
      throw io::UsageError("--optimizer: '" + v + "': must be sgd, rmsprop or adam");
    }
  });
  p.custom("--gradient", "KIND",
           "held-fixed (the paper's Algorithm 1: per-step updates with V held fixed) or "
           "fixed-point (the exact gradient through value iteration's fixed point, full batch, "
           "one update per epoch)",
           [&](const std::string& v) {
             using G = core::RewardTrainOptions::Gradient;
             if (v == "held-fixed") {
               options.train.gradient = G::kValueHeldFixed;
             } else if (v == "fixed-point") {
               options.train.gradient = G::kFixedPoint;
             } else {
               throw io::UsageError("--gradient: '" + v + "': must be held-fixed or fixed-point");
             }
           });
  bool skip_landing = false, keep_landing = false;
  p.flag("--skip-landing",
         "do not train on each demonstration's landing (final hover, descent, rest): a "
         "stationary field that learns the landing lands the first time it passes the spot",
         &skip_landing);
  p.flag("--keep-landing", "train on the landing too", &keep_landing);
  bool visited_only = false;
  p.flag("--visited-only",
         "fixed-point: update R only at states the demonstrations' beliefs touch (R stays 0 "
         "elsewhere)",
         &visited_only);
  p.flag("--zero-mean-reward", "re-centre R(s, .) to zero mean after every update", &zero_mean);
  p.flag("--no-zero-mean-reward", "do not re-centre R(s, .)", &no_zero_mean);
  p.option("--cruise-band", "M",
           "train only on steps within M below each demonstration's highest z "
           "(default: all steps; a negative M: all steps)",
           &cruise_band);
  p.custom("--vanilla-target", "KIND",
           "vanilla targets: cell-move (the cell-to-cell moves of the discretised "
           "demonstration, default) or dominant (the dominant basis action of each step)",
           [&](const std::string& v) {
             using T = core::RewardTrainOptions::Target;
             if (v == "cell-move") {
               options.vanilla_target = T::kCellMove;
             } else if (v == "dominant") {
               options.vanilla_target = T::kOneHot;
             } else {
               throw io::UsageError("--vanilla-target: '" + v + "': must be cell-move or dominant");
             }
           });
  double vanilla_min_speed = 0.0, vanilla_min_altitude = 0.0;
  p.option("--vanilla-min-speed", "MPS", "as --min-speed, for the vanilla run only",
           &vanilla_min_speed);
  p.option("--vanilla-min-altitude", "M", "as --min-altitude, for the vanilla run only",
           &vanilla_min_altitude);
  io::add_log_level_option(p);
  if (!p.parse(args)) {
    std::cout << p.help();
    return 0;
  }
  apply_flags(p, vehicle_limit_options(), parsed, &options);
  apply_flags(p, reward_options(), parsed, &options);
  core::VehicleLimits& limits = options.vehicle_limits;
  if (skip_landing) options.train.steps.skip_landing = true;
  if (keep_landing) options.train.steps.skip_landing = false;
  if (visited_only) options.train.update_unvisited = false;
  if (zero_mean) options.train.zero_mean_reward = true;
  if (no_zero_mean) options.train.zero_mean_reward = false;
  if (p.given("--cruise-band")) {
    options.train.steps.cruise_band_m =
        cruise_band < 0.0 ? std::numeric_limits<double>::infinity() : cruise_band;
  }
  if (p.given("--vanilla-min-speed") || p.given("--vanilla-min-altitude")) {
    core::StepSelection s = options.vanilla_steps.value_or(options.train.steps);
    if (p.given("--vanilla-min-speed")) {
      if (!(vanilla_min_speed >= 0.0)) throw io::UsageError("--vanilla-min-speed: must be >= 0");
      s.min_window_speed_mps = vanilla_min_speed;
    }
    if (p.given("--vanilla-min-altitude")) s.min_altitude_m = vanilla_min_altitude;
    options.vanilla_steps = s;
  }

  const core::DynamicsModel model = io::load_dynamics_model(model_path);
  io::CommandSampling sampling = io::CommandSampling::kZeroOrderHold;
  if (!params_path.empty()) {
    const io::DvpfConfig config = io::load_config(params_path);
    sampling = config.command_sampling;
    if (!(config.lattice == model.lattice)) {
      throw io::IoError({params_path}, "lattice mismatch: the config's lattice " +
                                           core::Lattice(config.lattice).describe() +
                                           " differs from the transition model " + model_path +
                                           "'s " + core::Lattice(model.lattice).describe());
    }
    if (config.dt_s != model.dt_s) {
      std::ostringstream msg;
      msg << "dt_s mismatch: the config's dt_s " << config.dt_s << " s differs from the "
          << "transition model " << model_path << "'s " << model.dt_s << " s";
      throw io::IoError({params_path}, msg.str());
    }
  }
  io::log_info("transition model ", model_path, ": lattice ",
               core::Lattice(model.lattice).describe(), ", dt ", model.dt_s, " s; ",
               options.train.epochs, " epochs per policy, seed ", options.train.seed,
               ", temperature ", options.train.temperature, ", gamma ", options.train.vi.gamma);
  const std::vector<core::Demonstration> demos = load_demos(demo_paths, model.dt_s, sampling);

  const auto epochs_total = static_cast<std::size_t>(options.train.epochs);
  io::ProgressLine progress("epoch", 2 * epochs_total);
  const RewardJobResult result = learn_rewards(
      demos, model, options, [&](core::PolicyKind kind, const core::RewardEpochReport& e) {
        const bool dvpf = kind == core::PolicyKind::kDvpf;
        std::ostringstream detail;
        detail << (dvpf ? "dvpf" : "vanilla") << " loss " << e.mean_loss << " residual "
               << e.bellman_residual;
        progress.update(static_cast<std::size_t>(e.epoch) + (dvpf ? 0 : epochs_total),
                        detail.str());
        check_stop();
      });
  if (limits.any()) {
    io::log_info("vehicle limits: ", result.limits.over_limits, " of ", result.limits.steps,
                 " training steps over them (", 100.0 * result.limits.fraction_over(),
                 " %); the field is shaped to them");
  }
  io::log_info("trained on ", result.dvpf_samples, " steps in ", progress.elapsed_s(),
               " s: final loss dvpf ", result.dvpf_final_loss, ", vanilla ",
               result.vanilla_final_loss);
  check_stop();
  io::save_policy(out_path, result.policy);
  io::log_info("wrote policy ", out_path);
  std::ostringstream json;
  write_reward_metrics_json(json, result, options);
  io::write_file_atomic(json_path, json.str());
  io::log_info("wrote metrics ", json_path);
  std::cout << "final loss: dvpf " << result.dvpf_final_loss << ", vanilla "
            << result.vanilla_final_loss << " (" << result.dvpf_samples << " steps)\n";
  return 0;
}

}  // namespace

io::Subcommand reward_subcommand() {
  return {"reward", "learn DVPF and vanilla QMDP-RCNN rewards, save a DVPF-POLICY file",
          run_reward};
}

}  // namespace dvpf::learner
