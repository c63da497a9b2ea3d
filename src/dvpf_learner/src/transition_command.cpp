// `dvpf_learn transition`: loads demonstration CSVs, trains the transition kernels, saves the
// model file, prints Table 1 and writes the metrics JSON.
#include <cstdio>
#include <iostream>
#include <sstream>
#include <vector>

#include "dvpf/io/args.hpp"
#include "dvpf/io/atomic_file.hpp"
#include "dvpf/io/config.hpp"
#include "dvpf/io/demonstration_csv.hpp"
#include "dvpf/io/log.hpp"
#include "dvpf/io/model_file.hpp"
#include "dvpf/io/progress.hpp"
#include "dvpf/io/stop_signal.hpp"
#include "dvpf/learner/demo_source.hpp"
#include "dvpf/learner/job_options.hpp"
#include "dvpf/learner/transition_job.hpp"
#include "subcommands.hpp"

namespace dvpf::learner {
namespace {

void throw_if_stopped() {
  if (io::stop_requested()) throw io::StopRequested{io::stop_signal()};
}

int run_transition(std::span<const std::string> args) {
  std::vector<std::string> demo_paths;
  std::vector<std::string> eval_paths;
  std::string out_path;
  std::string json_path;
  std::string params_path;
  std::string lattice_path;
  io::DvpfConfig parsed;  // the table's flags land here; apply_flags copies what was given
  io::ArgParser p("dvpf_learn transition",
                  "Learns the 8 transition kernels from demonstrations (executed or commanded\n"
                  "velocities as actions), saves a DVPF-TRANSITION model file, prints paper\n"
                  "Table 1 on the demonstrations and writes it as JSON. Beside the learned\n"
                  "model it always scores the nominal model (each action moves along its\n"
                  "axis at the commanded speed) and a least-squares linear velocity map fitted\n"
                  "to the same steps: cosine, velocity RMSE, log-likelihood of the next\n"
                  "state, filter tracking error with every 4th observation withheld; on\n"
                  "held-out flights too with --eval-demos.\n"
                  "Settings: built-in defaults < --params < --lattice < --dt/--epochs/--seed.");
  p.list("--demos", "FILE|BAG",
         "demonstration CSV files or dvpf_bag folders BAG[:POSE_TOPIC[,COMMAND_TOPIC]] (default "
         "topics dvpf/vehicle/pose, dvpf/vehicle/cmd_vel; see dvpf/learner/demo_source.hpp)",
         &demo_paths)
      .required();
  p.list("--eval-demos", "FILE|BAG",
         "held-out demonstrations (CSV files or bags, as --demos): the same metrics on "
         "flights not trained on (\"eval\")",
         &eval_paths);
  p.option("--out", "MODEL", "model file to write (DVPF-TRANSITION v1)", &out_path).required();
  p.option("--json", "METRICS", "metrics JSON file to write", &json_path).required();
  p.option("--params", "YAML", "DVPF config file (lattice, dt_s, training, ...)", &params_path);
  p.option("--lattice", "YAML", "config file whose `lattice` section is used", &lattice_path);
  add_flags(p, transition_options(), &parsed);
  io::add_log_level_option(p);
  if (!p.parse(args)) {
    std::cout << p.help();
    return 0;
  }

  io::DvpfConfig config;
  if (!params_path.empty()) config = io::load_config(params_path, config);
  if (!lattice_path.empty()) config.lattice = io::load_config(lattice_path, config).lattice;
  apply_flags(p, transition_options(), parsed, &config);
  const core::Lattice lattice(config.lattice);
  io::log_info("lattice ", lattice.describe(), ", dt ", config.dt_s, " s, ", config.training.epochs,
               " epochs, seed ", config.training.seed);

  std::vector<core::Demonstration> demos;
  for (const std::string& path : demo_paths) {
    throw_if_stopped();
    demos.push_back(load_demonstration(path, config.csv_options()));
    io::log_info("loaded ", path, ": ", demos.back().steps(), " steps of ", config.dt_s, " s");
  }

  std::vector<core::Demonstration> eval_demos;
  for (const std::string& path : eval_paths) {
    throw_if_stopped();
    eval_demos.push_back(load_demonstration(path, config.csv_options()));
    io::log_info("loaded held-out ", path, ": ", eval_demos.back().steps(), " steps");
  }
  if (const std::string w = executed_action_warning(demos); !w.empty()) io::log_warn(w);

  io::ProgressLine progress("epoch", static_cast<std::size_t>(config.training.epochs));
  TransitionJobResult result =
      learn_transitions(demos, config, [&](const core::TransitionEpochReport& e) {
        std::ostringstream detail;
        detail << "loss " << e.mean_loss << " lr " << e.learning_rate;
        progress.update(static_cast<std::size_t>(e.epoch), detail.str());
        throw_if_stopped();
      });
  io::log_info("trained on ", result.training_samples, " samples in ", progress.elapsed_s(), " s");
  if (result.clamped_states > 0) {
    io::log_warn(result.clamped_states, " observed states lay outside the lattice (clamped)");
  }
  if (io::log_enabled(io::LogLevel::kDebug)) {
    for (int j = 0; j < core::kNumActions; ++j) {
      const Eigen::Vector4d off = result.model.transition.expected_offset_cells(j);
      io::log_debug("kernel ", core::kActionNames[static_cast<std::size_t>(j)],
                    ": expected offset (dx, dy, dz, dyaw) = (", off[0], ", ", off[1], ", ", off[2],
                    ", ", off[3], ") cells, centre tap ",
                    result.model.transition.kernel(j)[core::kCentreTap]);
    }
  }
  throw_if_stopped();
  result.train = score_transitions(result, demos, config);
  throw_if_stopped();
  if (!eval_demos.empty()) {
    if (const std::string w = executed_action_warning(eval_demos); !w.empty()) {
      io::log_warn("held-out: ", w);
    }
    result.eval = score_transitions(result, eval_demos, config);
  }
  throw_if_stopped();

  io::save_dynamics_model(out_path, result.model);
  io::log_info("wrote model ", out_path);
  std::ostringstream json;
  write_metrics_json(json, result, config);
  io::write_file_atomic(json_path, json.str());
  io::log_info("wrote metrics ", json_path);
  std::cout << format_table1(result.table1);
  std::cout << "moving steps (commanded speed >= " << metrics_options(config).steps.moving_speed_mps
            << " m/s):\n"
            << format_table1(result.train->learned.table1_moving);
  std::cout << format_comparison(*result.train, "training demonstrations");
  if (result.eval) std::cout << format_comparison(*result.eval, "held-out demonstrations");
  if (!result.commanded_actions) {
    std::cout << "WARNING: the actions are executed velocities (no commanded velocity in the "
                 "demonstrations): the cosine is not evidence of learning\n";
  }
  return 0;
}

}  // namespace

io::Subcommand transition_subcommand() {
  return {"transition", "learn transition kernels from demonstrations, print Table 1",
          run_transition};
}

}  // namespace dvpf::learner
