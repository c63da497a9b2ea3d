// dvpf_sim: command-line front end of the simulator library.
//   dvpf_sim dataset --seed N --out DIR [--small] [--conditions LIST] [--flights-per-condition N]
//                    [--params FILE] [--log-level LEVEL]
//   dvpf_sim world   --seed N --out FILE.yaml
//   dvpf_sim fly     --out FILE.csv [--seed N] [--radius M] [--speed MPS] [--laps N]
//                    [--vertical] [--fans] [--world FILE.yaml]
#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "dvpf/io/args.hpp"
#include "dvpf/sim/circle_expert.hpp"
#include "dvpf/sim/dataset.hpp"
#include "dvpf/sim/error.hpp"
#include "dvpf/sim/params_io.hpp"
#include "dvpf/sim/sim_time.hpp"
#include "dvpf/sim/world_generator.hpp"
#include "dvpf/sim/world_io.hpp"

namespace {

std::atomic<bool> g_stop{false};  // set by SIGINT/SIGTERM; polled by the library

extern "C" void on_signal(int) { g_stop.store(true); }

enum class Level { kDebug = 0, kInfo = 1, kWarn = 2, kError = 3 };
Level g_level = Level::kInfo;

void log(Level level, const std::string& msg) {
  static const char* names[] = {"debug", "info", "warn", "error"};
  if (level < g_level) return;
  std::fprintf(stderr, "[dvpf_sim] [%s] %s\n", names[static_cast<int>(level)], msg.c_str());
}

constexpr const char* kUsage = R"(usage: dvpf_sim <command> [options]

commands:
  dataset   write the paper's simulated demonstration sets (deterministic by seed)
            --seed N        seed (default 0)
            --out DIR       output folder (required)
            --small         quick set for tests (3 goal demos, 2 short circle flights)
            --conditions L  also whole flights (take-off, hover, transits under position
                            hold, velocity-command manoeuvre, landing) per disturbance
                            condition, comma-separated, or "all": clean, push, gain,
                            drag_asymmetry, learnable, noise, lag (see
                            dvpf/sim/response_error.hpp)
            --flights-per-condition N   (default 4; 2 with --small)
  world     write one random obstacle world
            --seed N --out FILE.yaml
  fly       fly one circle expert flight and write its demonstration CSV
            --out FILE.csv [--seed N] [--radius M] [--speed MPS] [--laps N]
            [--vertical] [--fans] [--world FILE.yaml]

common options:
  --params FILE       YAML parameters (sections vehicle, controller, mocap, dataset)
  --log-level LEVEL   debug | info | warn | error (default info)
  --help              this text

Exit codes: 0 done, 1 error, 2 bad usage, 130 interrupted (SIGINT/SIGTERM).
)";

struct Args {
  std::string command;
  std::map<std::string, std::string> values;
  std::vector<std::string> flags;
  bool has(const std::string& f) const {
    for (const auto& x : flags) {
      if (x == f) return true;
    }
    return false;
  }
};

using dvpf::io::UsageError;

Args parse(int argc, char** argv) {
  Args a;
  const std::vector<std::string> valued{
      "--seed",  "--out",  "--params", "--log-level",  "--radius",
      "--speed", "--laps", "--world",  "--conditions", "--flights-per-condition"};
  const std::vector<std::string> flags{"--small", "--vertical", "--fans", "--help"};
  for (int i = 1; i < argc; ++i) {
    const std::string s = argv[i];
    bool known = false;
    for (const auto& v : valued) {
      if (s == v) {
        if (i + 1 >= argc) throw UsageError(s + " needs a value");
        a.values[s] = argv[++i];
        known = true;
      }
    }
    for (const auto& f : flags) {
      if (s == f) {
        a.flags.push_back(s);
        known = true;
      }
    }
    if (!known) {
      if (s.rfind("--", 0) == 0 || !a.command.empty())
        throw UsageError("unknown argument '" + s + "'");
      a.command = s;
    }
  }
  return a;
}

std::uint64_t parse_u64(const std::string& name, const std::string& v) {
  try {
    std::size_t pos = 0;
    const unsigned long long x = std::stoull(v, &pos);
    if (pos != v.size()) throw std::invalid_argument(v);
    return x;
  } catch (const std::exception&) {
    throw UsageError(name + " expects a non-negative integer, got '" + v + "'");
  }
}

double parse_double(const std::string& name, const std::string& v) {
  try {
    std::size_t pos = 0;
    const double x = std::stod(v, &pos);
    if (pos != v.size()) throw std::invalid_argument(v);
    return x;
  } catch (const std::exception&) {
    throw UsageError(name + " expects a number, got '" + v + "'");
  }
}

int run_dataset(const Args& a, dvpf::sim::DatasetOptions opts) {
  if (!a.values.count("--out")) throw UsageError("dataset needs --out DIR");
  opts.small = a.has("--small");
  if (a.values.count("--conditions")) {
    const std::string& list = a.values.at("--conditions");
    opts.conditions.clear();
    if (list == "all") {
      opts.conditions = dvpf::sim::disturbance_condition_names();
    } else {
      std::size_t start = 0;
      while (start <= list.size()) {
        const std::size_t comma = std::min(list.find(',', start), list.size());
        const std::string name = list.substr(start, comma - start);
        if (!dvpf::sim::disturbance_condition(name)) {
          throw UsageError("--conditions: unknown condition '" + name + "'");
        }
        opts.conditions.push_back(name);
        start = comma + 1;
      }
    }
  }
  if (a.values.count("--flights-per-condition")) {
    opts.flights_per_condition = static_cast<int>(
        parse_u64("--flights-per-condition", a.values.at("--flights-per-condition")));
  }
  dvpf::sim::DatasetCallbacks cb;
  cb.stop = &g_stop;
  cb.warn = [](const std::string& m) { log(Level::kDebug, m); };
  cb.progress = [](int done, int total, const std::string& file) {
    char buf[512];
    std::snprintf(buf, sizeof(buf), "[%d/%d] %s", done, total, file.c_str());
    log(Level::kInfo, buf);
  };
  log(Level::kInfo, "generating dataset seed " + std::to_string(opts.seed) + " into " +
                        a.values.at("--out") + (opts.small ? " (small)" : ""));
  const auto summary = dvpf::sim::generate_dataset(opts, a.values.at("--out"), cb);
  if (summary.cancelled) {
    log(Level::kWarn, "interrupted; the output folder is incomplete (no manifest)");
    return 130;
  }
  log(Level::kInfo,
      "wrote " + std::to_string(summary.entries.size()) + " demonstrations and manifest.yaml");
  return 0;
}

int run_world(const Args& a, const dvpf::sim::DatasetOptions& opts) {
  if (!a.values.count("--out")) throw UsageError("world needs --out FILE.yaml");
  const auto world = dvpf::sim::generate_world(opts.world_generator, opts.seed);
  dvpf::sim::save_world(world, a.values.at("--out"));
  log(Level::kInfo, "wrote " + a.values.at("--out"));
  return 0;
}

int run_fly(const Args& a, const dvpf::sim::DatasetOptions& opts) {
  using namespace dvpf::sim;
  if (!a.values.count("--out")) throw UsageError("fly needs --out FILE.csv");
  CircleExpertParams cp;
  if (a.has("--vertical")) {
    cp.plane = CirclePlane::kVertical;
    cp.radius_m = 0.7;
    cp.speed_mps = 1.0;
    cp.center_W_m = Eigen::Vector3d(0.0, 0.0, 1.0);
    cp.yaw_mode = YawMode::kFixed;
    cp.fixed_yaw_rad = 0.5 * kPi;
  }
  if (a.values.count("--radius")) cp.radius_m = parse_double("--radius", a.values.at("--radius"));
  if (a.values.count("--speed")) cp.speed_mps = parse_double("--speed", a.values.at("--speed"));
  if (a.values.count("--laps")) {
    cp.laps = static_cast<int>(parse_u64("--laps", a.values.at("--laps")));
  }
  SimulatorConfig sc;
  sc.vehicle = opts.vehicle;
  sc.controller = opts.controller;
  sc.mocap = opts.mocap;
  sc.seed = opts.seed;
  if (a.values.count("--world")) sc.world = load_world(a.values.at("--world"));
  if (a.has("--fans") && sc.world.fans.empty()) {
    Fan f;
    f.p_W_m = Eigen::Vector3d(-3.1, 0.0, 0.8);
    f.direction_W = Eigen::Vector3d::UnitX();
    f.speed_mps = 6.0;
    f.nozzle_radius_m = 0.5;
    sc.world.fans.push_back(f);
  }
  sc.initial_p_W_m = Eigen::Vector3d(cp.center_W_m.x(), cp.center_W_m.y(), 0.0);
  Simulator sim(sc);
  log(Level::kInfo, "flying " + std::to_string(cp.laps) + " laps");
  const Demonstration demo = fly_circle(sim, cp, &g_stop);
  save_demonstration_csv(demo, a.values.at("--out"));
  char buf[200];
  std::snprintf(buf, sizeof(buf),
                "wrote %zu rows; mean circle error %.4f m, max %.4f m, completed %s",
                demo.samples.size(), demo.mean_tracking_error_m, demo.max_tracking_error_m,
                demo.completed ? "yes" : "no");
  log(Level::kInfo, buf);
  return g_stop.load() ? 130 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    const Args a = parse(argc, argv);
    if (a.has("--help") || a.command.empty()) {
      std::fputs(kUsage, a.has("--help") ? stdout : stderr);
      return a.has("--help") ? 0 : 2;
    }
    if (a.values.count("--log-level")) {
      const std::string& l = a.values.at("--log-level");
      if (l == "debug")
        g_level = Level::kDebug;
      else if (l == "info")
        g_level = Level::kInfo;
      else if (l == "warn")
        g_level = Level::kWarn;
      else if (l == "error")
        g_level = Level::kError;
      else
        throw UsageError("--log-level expects debug|info|warn|error, got '" + l + "'");
    }
    dvpf::sim::DatasetOptions opts;
    if (a.values.count("--seed")) opts.seed = parse_u64("--seed", a.values.at("--seed"));
    if (a.values.count("--params")) dvpf::sim::apply_params_file(a.values.at("--params"), opts);
    if (a.command == "dataset") return run_dataset(a, opts);
    if (a.command == "world") return run_world(a, opts);
    if (a.command == "fly") return run_fly(a, opts);
    throw UsageError("unknown command '" + a.command + "'");
  } catch (const UsageError& e) {
    std::fprintf(stderr, "dvpf_sim: %s\n\n%s", e.what(), kUsage);
    return 2;
  } catch (const std::exception& e) {
    log(Level::kError, e.what());
    return 1;
  }
}
