// dvpf_reward_net: paper Table 3. `reward-net` trains the reward network on goal-directed
// demonstrations in many worlds; `evaluate-goal` flies DVPF (network reward), the tabular
// vanilla QMDP-RCNN and a hand-written reward in training and novel worlds.
#include <algorithm>
#include <array>
#include <chrono>
#include <iomanip>
#include <sstream>

#include <torch/torch.h>

#include "dvpf/core/qmdp_policy.hpp"
#include "dvpf/core/reward_learner.hpp"
#include "dvpf/io/args.hpp"
#include "dvpf/io/atomic_file.hpp"
#include "dvpf/io/json.hpp"
#include "dvpf/io/log.hpp"
#include "dvpf/io/stop_signal.hpp"
#include "dvpf/io/yaml_reader.hpp"
#include "dvpf/reward_net/goal_task.hpp"
#include "dvpf/reward_net/net_trainer.hpp"
#include "dvpf/sim/world_io.hpp"

namespace dvpf::reward_net {
namespace {

void check_stop() {
  if (io::stop_requested()) throw io::StopRequested{io::stop_signal()};
}

struct Params {
  NetTrainOptions train;
  GoalTaskOptions task;
  int starts = 4;
  int solve_sweeps = 300;
  int vanilla_epochs = 20;
};

void set_gradient(const std::string& what, const std::string& v, NetTrainOptions& o) {
  if (v == "held-fixed") {
    o.gradient = NetTrainOptions::Gradient::kValueHeldFixed;
  } else if (v == "fixed-point") {
    o.gradient = NetTrainOptions::Gradient::kFixedPoint;
  } else {
    throw io::UsageError(what + ": '" + v + "': must be held-fixed or fixed-point");
  }
}

void load_params(const std::string& path, Params& p) {
  const io::YamlReader r(path, &io::throw_as<io::UsageError>);
  const YAML::Node root = r.load(io::read_file(path));
  if (!root) return;
  r.check_keys(root, "", {"train", "task", "evaluate"});
  if (const auto t = root["train"]) {
    r.check_keys(t, "train",
                 {"epochs", "learning_rate", "hidden", "temperature", "chunk_steps",
                  "sweeps_per_trajectory", "gamma", "seed", "reward_bound", "gradient",
                  "forward_sweeps", "adjoint_sweeps", "soft_temperature"});
    if (t["gradient"])
      set_gradient("train.gradient",
                   r.value<std::string>(t["gradient"], "train.gradient", "a string"), p.train);
    if (t["forward_sweeps"])
      p.train.forward_sweeps =
          r.value<int>(t["forward_sweeps"], "train.forward_sweeps", "an integer");
    if (t["adjoint_sweeps"])
      p.train.adjoint_sweeps =
          r.value<int>(t["adjoint_sweeps"], "train.adjoint_sweeps", "an integer");
    if (t["soft_temperature"])
      p.train.vi.soft_temperature =
          r.value<double>(t["soft_temperature"], "train.soft_temperature", "a number");
    if (t["reward_bound"])
      p.train.net.reward_bound =
          r.value<double>(t["reward_bound"], "train.reward_bound", "a number");
    if (t["epochs"]) p.train.epochs = r.value<int>(t["epochs"], "train.epochs", "an integer");
    if (t["learning_rate"])
      p.train.learning_rate =
          r.value<double>(t["learning_rate"], "train.learning_rate", "a number");
    if (t["hidden"]) p.train.net.hidden = r.value<int>(t["hidden"], "train.hidden", "an integer");
    if (t["temperature"])
      p.train.temperature = r.value<double>(t["temperature"], "train.temperature", "a number");
    if (t["chunk_steps"])
      p.train.chunk_steps =
          r.value<std::size_t>(t["chunk_steps"], "train.chunk_steps", "an integer");
    if (t["sweeps_per_trajectory"])
      p.train.sweeps_per_trajectory =
          r.value<int>(t["sweeps_per_trajectory"], "train.sweeps_per_trajectory", "an integer");
    if (t["gamma"]) p.train.vi.gamma = r.value<double>(t["gamma"], "train.gamma", "a number");
    if (t["seed"]) p.train.seed = r.value<std::uint64_t>(t["seed"], "train.seed", "an integer");
  }
  if (const auto t = root["task"]) {
    r.check_keys(t, "task",
                 {"dt_s", "move_probability", "clouds_per_world", "map_resolution_m",
                  "downsample_leaf_m", "demos_per_world"});
    if (t["demos_per_world"])
      p.task.demos_per_world =
          r.value<int>(t["demos_per_world"], "task.demos_per_world", "an integer");
    if (t["dt_s"]) p.task.dt_s = r.value<double>(t["dt_s"], "task.dt_s", "a number");
    if (t["move_probability"])
      p.task.move_probability =
          r.value<double>(t["move_probability"], "task.move_probability", "a number");
    if (t["clouds_per_world"])
      p.task.clouds_per_world =
          r.value<int>(t["clouds_per_world"], "task.clouds_per_world", "an integer");
    if (t["map_resolution_m"])
      p.task.map.resolution_m =
          r.value<double>(t["map_resolution_m"], "task.map_resolution_m", "a number");
    if (t["downsample_leaf_m"])
      p.task.map.downsample_leaf_m =
          r.value<double>(t["downsample_leaf_m"], "task.downsample_leaf_m", "a number");
  }
  if (const auto t = root["evaluate"]) {
    r.check_keys(t, "evaluate", {"starts", "solve_sweeps", "vanilla_epochs"});
    if (t["starts"]) p.starts = r.value<int>(t["starts"], "evaluate.starts", "an integer");
    if (t["solve_sweeps"])
      p.solve_sweeps = r.value<int>(t["solve_sweeps"], "evaluate.solve_sweeps", "an integer");
    if (t["vanilla_epochs"])
      p.vanilla_epochs = r.value<int>(t["vanilla_epochs"], "evaluate.vanilla_epochs", "an integer");
  }
}

/// "FIRST:COUNT" -> seeds FIRST .. FIRST + COUNT - 1.
std::vector<std::uint64_t> parse_seeds(const std::string& flag, const std::string& text) {
  const auto colon = text.find(':');
  try {
    if (colon == std::string::npos) throw std::invalid_argument("no colon");
    const std::uint64_t first = std::stoull(text.substr(0, colon));
    const int count = std::stoi(text.substr(colon + 1));
    if (count < 1) throw std::invalid_argument("count");
    std::vector<std::uint64_t> seeds;
    for (int i = 0; i < count; ++i) seeds.push_back(first + static_cast<std::uint64_t>(i));
    return seeds;
  } catch (const std::exception&) {
    throw io::UsageError(flag + ": expected FIRST:COUNT (e.g. 1000:30), got '" + text + "'");
  }
}

/// Training worlds: from world YAML + demo CSV pairs (dvpf_sim dataset), or generated.
std::vector<GoalWorld> load_or_make_worlds(const GoalTaskOptions& task,
                                           const std::vector<std::string>& world_files,
                                           const std::vector<std::string>& demo_files,
                                           const std::vector<std::uint64_t>& seeds, bool with_demo,
                                           const std::string& what) {
  std::vector<GoalWorld> worlds;
  const auto t0 = std::chrono::steady_clock::now();
  const std::size_t total = world_files.empty() ? seeds.size() : world_files.size();
  for (std::size_t i = 0; i < total; ++i) {
    check_stop();
    if (!world_files.empty()) {
      GoalWorld w;
      w.world = sim::load_world(world_files[i]);
      w.seed = i;
      if (with_demo) {
        sim::Demonstration d;
        d.samples = sim::load_demonstration_csv(demo_files[i]);
        d.rate_hz = d.samples.size() > 1 ? (static_cast<double>(d.samples.size()) - 1.0) /
                                               (d.samples.back().t_s - d.samples.front().t_s)
                                         : 50.0;
        w.demos.push_back(to_core_demonstration(d, task.dt_s));
      }
      w.features = world_features(task, w.world, 1000 + i);
      worlds.push_back(std::move(w));
    } else {
      worlds.push_back(make_goal_world(task, seeds[i], with_demo));
    }
    io::log_info(what, " world ", i + 1, "/", total, " (seed ", worlds.back().seed, ", ",
                 worlds.back().demos.empty() ? 0 : worlds.back().demos[0].steps(), " steps), ",
                 std::fixed, std::setprecision(1),
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
                 " s");
  }
  return worlds;
}

void add_world_options(io::ArgParser& p, std::vector<std::string>* worlds,
                       std::vector<std::string>* demos, std::string* seeds,
                       const std::string& seeds_flag, const std::string& seeds_help) {
  p.list("--worlds", "YAML", "world files (dvpf_sim dataset worlds/goal_*.yaml), with --demos",
         worlds);
  p.list("--demos", "CSV", "demonstration CSVs, one per --worlds file, same order", demos);
  p.option(seeds_flag, "FIRST:COUNT", seeds_help, seeds);
}

int run_train(std::span<const std::string> args) {
  std::vector<std::string> world_files, demo_files;
  std::string seeds_text = "1000:30", out_path, params_path;
  int epochs = -1;
  std::string gradient;
  io::ArgParser p("dvpf_reward_net reward-net",
                  "Trains the fully convolutional reward network (paper Table 3) by QMDP-RCNN\n"
                  "inverse RL over many worlds (Algorithm 1; by default with the exact gradient\n"
                  "through value iteration's fixed point, one update per world per epoch;\n"
                  "--gradient held-fixed: the paper's, delayed feedback per trajectory).\n"
                  "Worlds come from --worlds/--demos or are generated from --world-seeds (the\n"
                  "goal expert flies one demonstration in each; the third-person camera's cloud\n"
                  "is integrated into an OctoMap and sampled on the lattice).");
  add_world_options(p, &world_files, &demo_files, &seeds_text, "--world-seeds",
                    "generate the training worlds from these seeds (default 1000:30)");
  p.option("--out", "NET", "network file to write (torch archive)", &out_path).required();
  p.option("--params", "YAML", "parameters (see config/reward_net.yaml)", &params_path);
  p.option("--epochs", "N", "epochs (overrides the params)", &epochs);
  p.option("--gradient", "KIND",
           "held-fixed (the paper's: per trajectory, V held fixed) or fixed-point (the exact "
           "gradient through value iteration's fixed point, one update per world; overrides "
           "the params)",
           &gradient);
  io::add_log_level_option(p);
  if (!p.parse(args)) {
    std::cout << p.help();
    return 0;
  }
  if (world_files.size() != demo_files.size()) {
    throw io::UsageError("--worlds and --demos need the same number of files");
  }
  Params params;
  if (!params_path.empty()) load_params(params_path, params);
  if (epochs >= 0) params.train.epochs = epochs;
  if (!gradient.empty()) set_gradient("--gradient", gradient, params.train);
  torch::set_num_threads(2);
  const auto& task = params.task;
  const auto worlds = load_or_make_worlds(task, world_files, demo_files,
                                          parse_seeds("--world-seeds", seeds_text), true, "train");
  const core::Lattice lattice = goal_lattice(task);
  const core::ActionBasis basis = goal_basis(task);
  params.train.min_speed_mps = task.min_speed_mps;
  std::vector<TrainWorld> train;
  for (const auto& w : worlds) {
    train.push_back(make_train_world(lattice, basis, w.features, w.demos, params.train));
  }
  RewardNetTrainer trainer(lattice, goal_transition_model(task), params.train, std::move(train));
  const auto t0 = std::chrono::steady_clock::now();
  trainer.train(
      [&](const NetEpochReport& r) {
        io::log_info("epoch ", r.epoch, "/", params.train.epochs, ": loss ", std::setprecision(5),
                     r.mean_loss, " over ", r.steps, " steps, ", r.trajectories, " trajectories, ",
                     std::setprecision(3), r.seconds, " s");
      },
      [] { return io::stop_requested(); });
  check_stop();
  io::log_info("trained in ",
               std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
               " s; loss with converged V: ", trainer.evaluate_loss(params.solve_sweeps));
  save_reward_net(trainer.net(), out_path);
  io::log_info("wrote ", out_path);
  return 0;
}

struct Scores {
  GoalScore dvpf, vanilla, handcrafted;
};

/// The vanilla QMDP-RCNN's tabular reward learned from `demos` (one-hot targets, nearest-cell
/// beliefs), its Q after the learner's final sweeps.
std::vector<float> train_vanilla(std::span<const core::Demonstration> demos, const Params& params) {
  const auto& task = params.task;
  core::RewardTrainOptions vo;
  vo.target = core::RewardTrainOptions::Target::kOneHot;
  vo.belief = core::RewardTrainOptions::BeliefSource::kNearestCell;
  vo.epochs = params.vanilla_epochs;
  vo.vi = params.train.vi;
  vo.steps.min_window_speed_mps = task.min_speed_mps;
  vo.steps.speed_window_s = task.dt_s;
  core::RewardLearner vanilla(goal_lattice(task), goal_transition_model(task), goal_basis(task),
                              vo);
  vanilla.add_demonstrations(demos);
  vanilla.train();
  return {vanilla.planner().q().begin(), vanilla.planner().q().end()};
}

/// vanilla_q empty: the vanilla reward is learned per world from the world's own
/// demonstrations (training worlds, as the paper's tabular baseline); otherwise vanilla_q
/// (learned from every training world) flies every world.
Scores evaluate_worlds(const std::vector<GoalWorld>& worlds, RewardNet& net,
                       const std::vector<float>& vanilla_q, const Params& params, double mean_speed,
                       const std::string& what) {
  const auto& task = params.task;
  const core::Lattice lattice = goal_lattice(task);
  const core::ActionBasis basis = goal_basis(task);
  core::ValueIteration vi(lattice, goal_transition_model(task), params.train.vi);
  const auto speed =
      core::SpeedModel::from_parts(lattice, std::vector<double>(lattice.size(), 0.0),
                                   std::vector<double>(lattice.size(), 0.0), mean_speed, 1.0);
  core::PolicyOptions po;
  po.temperature = params.train.temperature;
  Scores s;
  double peak_distance_sum = 0.0;
  for (std::size_t i = 0; i < worlds.size(); ++i) {
    check_stop();
    const auto& w = worlds[i];
    const std::uint64_t seed = 77 + i;
    solve_with_network(net, w.features, vi, params.solve_sweeps);
    {
      // Diagnostic: where the network's value peaks, against the goal.
      const auto v = vi.value();
      const auto best = static_cast<std::size_t>(std::max_element(v.begin(), v.end()) - v.begin());
      const core::State4 p = lattice.point(best);
      peak_distance_sum += (p.head<3>() - w.world.goal->center_m).norm();
    }
    core::VectorPolicyField dvpf(lattice, basis, {vi.q().begin(), vi.q().end()}, speed,
                                 core::PolicyKind::kDvpf, po);
    s.dvpf.add(evaluate_goal_policy(dvpf, w, task, params.starts, seed));
    core::VectorPolicyField vanilla(lattice, basis,
                                    vanilla_q.empty() ? train_vanilla(w.demos, params) : vanilla_q,
                                    speed, core::PolicyKind::kVanilla, po);
    s.vanilla.add(evaluate_goal_policy(vanilla, w, task, params.starts, seed));
    vi.reset();
    const auto hr = handcrafted_reward(w.features, lattice);
    std::copy(hr.begin(), hr.end(), vi.reward().begin());
    vi.solve(params.solve_sweeps);
    core::VectorPolicyField hand(lattice, basis, {vi.q().begin(), vi.q().end()}, speed,
                                 core::PolicyKind::kDvpf, po);
    s.handcrafted.add(evaluate_goal_policy(hand, w, task, params.starts, seed));
    io::log_info(what, " world ", i + 1, "/", worlds.size(), ": success dvpf ", s.dvpf.success,
                 " vanilla ", s.vanilla.success, " hand-written ", s.handcrafted.success);
  }
  io::log_info(what, ": the network's V peaks on average ",
               peak_distance_sum / static_cast<double>(std::max<std::size_t>(1, worlds.size())),
               " m from the goal centre");
  return s;
}

io::Json score_json(const GoalScore& s) {
  return {{"distance", s.distance},
          {"distance_m", s.distance_m},
          {"success", s.success},
          {"success_0.25m", s.success_tight},
          {"collision_rate", s.collision_rate},
          {"rollouts", s.rollouts}};
}

int run_evaluate(std::span<const std::string> args) {
  std::vector<std::string> world_files, demo_files;
  std::string train_seeds = "1000:30", novel_seeds = "500000:20", net_path, json_path, params_path;
  int starts = -1;
  io::ArgParser p("dvpf_reward_net evaluate-goal",
                  "Paper Table 3: flies the network's DVPF field, the tabular vanilla QMDP-RCNN\n"
                  "(trained here: per training world on its demonstration, in novel worlds on\n"
                  "all of them; one-hot targets, nearest-cell beliefs) and a hand-written reward "
                  "(red goal attracts, occupied\n"
                  "voxels repel; same VI, same field) on the simulator from several starts per\n"
                  "world, in the training worlds and in novel worlds from disjoint seeds.\n"
                  "Success: ending within 0.5 m (0.1 of the 5 m arena) of the goal centre; the\n"
                  "0.25 m rate beside it. distance: final distance / 5 m.");
  add_world_options(p, &world_files, &demo_files, &train_seeds, "--train-seeds",
                    "the training worlds' seeds (default 1000:30, as reward-net)");
  p.option("--novel-seeds", "FIRST:COUNT", "novel worlds' seeds (default 500000:20)", &novel_seeds);
  p.option("--net", "NET", "network file (reward-net --out)", &net_path).required();
  p.option("--json", "FILE", "metrics JSON to write", &json_path).required();
  p.option("--params", "YAML", "parameters (see config/reward_net.yaml)", &params_path);
  p.option("--starts", "N", "rollouts per world (overrides the params)", &starts);
  io::add_log_level_option(p);
  if (!p.parse(args)) {
    std::cout << p.help();
    return 0;
  }
  if (world_files.size() != demo_files.size()) {
    throw io::UsageError("--worlds and --demos need the same number of files");
  }
  Params params;
  if (!params_path.empty()) load_params(params_path, params);
  if (starts > 0) params.starts = starts;
  torch::set_num_threads(2);
  const auto train_list = parse_seeds("--train-seeds", train_seeds);
  const auto novel_list = parse_seeds("--novel-seeds", novel_seeds);
  for (auto s : novel_list) {
    for (auto t : train_list) {
      if (s == t) throw io::UsageError("--novel-seeds overlap --train-seeds");
    }
  }
  auto net = load_reward_net(net_path);
  net->eval();
  const auto& task = params.task;
  const auto train = load_or_make_worlds(task, world_files, demo_files, train_list, true, "train");
  const auto novel = load_or_make_worlds(task, {}, {}, novel_list, false, "novel");

  // The vanilla QMDP-RCNN: in each training world a tabular reward from that world's
  // demonstration; in novel worlds (no demonstrations) the tabular reward from all of them.
  const core::ActionBasis basis = goal_basis(task);
  std::vector<core::Demonstration> demos;
  double speed_sum = 0.0;
  std::size_t speed_n = 0;
  for (const auto& w : train) {
    for (const auto& d : w.demos) {
      demos.push_back(d);
      for (const auto& a : d.action) {
        if (a.head<3>().norm() < task.min_speed_mps) continue;
        speed_sum += basis.scaled_l1(a);
        ++speed_n;
      }
    }
  }
  const std::vector<float> vanilla_q = train_vanilla(demos, params);
  const double mean_speed = speed_n > 0 ? speed_sum / static_cast<double>(speed_n) : 1.0;

  const Scores st = evaluate_worlds(train, net, {}, params, mean_speed, "train");
  const Scores sn = evaluate_worlds(novel, net, vanilla_q, params, mean_speed, "novel");
  io::Json j;
  const auto method = [](const GoalScore& a, const GoalScore& b) {
    return io::Json{{"train", score_json(a)}, {"novel", score_json(b)}};
  };
  j["table3"] = {{"dvpf", method(st.dvpf, sn.dvpf)},
                 {"vanilla", method(st.vanilla, sn.vanilla)},
                 {"handcrafted", method(st.handcrafted, sn.handcrafted)}};
  j["rollouts"] = st.dvpf.rollouts + sn.dvpf.rollouts;
  j["train_worlds"] = train.size();
  j["novel_worlds"] = novel.size();
  j["success_radius_m"] = task.success_radius_m;
  j["train_seeds"] = train_seeds;
  j["novel_seeds"] = novel_seeds;
  io::write_file_atomic(json_path, io::json_text(std::move(j)));
  std::cout << "Table 3 (distance = final distance / 5 m; success within 0.5 m | 0.25 m)\n";
  const auto row = [](const char* worlds, const char* name, const GoalScore& s) {
    std::cout << std::left << std::setw(8) << worlds << std::setw(13) << name << std::fixed
              << std::setprecision(3) << " distance " << s.distance << "  success "
              << std::setprecision(1) << 100.0 * s.success << " % | " << 100.0 * s.success_tight
              << " %  collisions " << 100.0 * s.collision_rate << " %\n";
  };
  row("train", "dvpf", st.dvpf);
  row("train", "vanilla", st.vanilla);
  row("train", "hand-written", st.handcrafted);
  row("novel", "dvpf", sn.dvpf);
  row("novel", "vanilla", sn.vanilla);
  row("novel", "hand-written", sn.handcrafted);
  return 0;
}

}  // namespace
}  // namespace dvpf::reward_net

int main(int argc, char** argv) {
  const std::array commands = {
      dvpf::io::Subcommand{"reward-net", "train the reward network (paper Table 3)",
                           dvpf::reward_net::run_train},
      dvpf::io::Subcommand{"evaluate-goal", "Table 3: DVPF vs vanilla vs hand-written reward",
                           dvpf::reward_net::run_evaluate},
  };
  return dvpf::io::run_subcommands("dvpf_reward_net",
                                   "Reward network on point-cloud features (paper Table 3).",
                                   commands, argc, argv);
}
