#include "dvpf/sim/dataset.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>

#include "dvpf/io/demonstration_csv.hpp"
#include "dvpf/sim/circle_expert.hpp"
#include "dvpf/sim/error.hpp"
#include "dvpf/sim/goal_expert.hpp"
#include "dvpf/sim/response_error.hpp"
#include "dvpf/sim/sim_time.hpp"
#include "dvpf/sim/simulator.hpp"
#include "dvpf/sim/world_io.hpp"
#include "random.hpp"

namespace dvpf::sim {
namespace {

constexpr int kMaxAttempts = 40;
// Seeds written to the manifest stay below 2^53 so any YAML/JSON reader holds them exactly.
constexpr std::uint64_t kSeedMask = (std::uint64_t{1} << 53) - 1;

std::string indexed(const char* prefix, int i, const char* ext) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%s_%03d%s", prefix, i, ext);
  return buf;
}

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.6f", v);
  return buf;
}

std::vector<Fan> random_fans(std::mt19937_64& rng, const ArenaBounds& arena) {
  std::vector<Fan> fans;
  Fan a;
  a.p_W_m = Eigen::Vector3d(arena.min_m.x() - 0.6, detail::uniform(rng, -1.0, 1.0),
                            detail::uniform(rng, 0.5, 1.2));
  a.direction_W = Eigen::Vector3d(1.0, detail::uniform(rng, -0.25, 0.25), 0.0).normalized();
  a.speed_mps = detail::uniform(rng, 5.0, 7.0);
  a.nozzle_radius_m = 0.45;
  a.spread_rad = detail::uniform(rng, 0.15, 0.3);
  fans.push_back(a);
  Fan b;
  b.p_W_m = Eigen::Vector3d(detail::uniform(rng, -1.0, 1.0), arena.max_m.y() + 0.6,
                            detail::uniform(rng, 0.5, 1.2));
  b.direction_W = Eigen::Vector3d(detail::uniform(rng, -0.25, 0.25), -1.0, 0.0).normalized();
  b.speed_mps = detail::uniform(rng, 5.0, 7.0);
  b.nozzle_radius_m = 0.45;
  b.spread_rad = detail::uniform(rng, 0.15, 0.3);
  fans.push_back(b);
  return fans;
}

void write_text(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw SimError("generate_dataset: cannot write '" + path.string() + "'");
  out << text;
}

}  // namespace

Demonstration fly_condition_flight(const DatasetOptions& o, const DisturbanceCondition& condition,
                                   std::uint64_t seed, const std::atomic<bool>* stop) {
  std::mt19937_64 rng(seed);
  SimulatorConfig sc;
  sc.vehicle = o.vehicle;
  sc.controller = o.controller;
  sc.mocap = o.mocap;
  sc.control_noise = condition.noise;
  sc.response_error = condition.response;
  sc.seed = seed;
  sc.initial_p_W_m =
      Eigen::Vector3d(detail::uniform(rng, -1.0, 1.0), detail::uniform(rng, -1.0, 1.0), 0.0);
  sc.initial_yaw_rad = detail::uniform(rng, -kPi, kPi);
  Simulator sim(sc);
  WholeFlightParams wp = o.whole_flight;
  wp.seed = seed;
  return fly_whole_flight(sim, wp, stop);
}

void DatasetOptions::validate() const {
  if (goal_demos < 0 || circle_flights < 0 || goal_demos > 10000 || circle_flights > 10000) {
    throw SimError("DatasetOptions: goal_demos and circle_flights must be in [0, 10000]");
  }
  if (!(goal_rate_hz >= 1.0 && goal_rate_hz <= 1000.0) ||
      !(circle_rate_hz >= 1.0 && circle_rate_hz <= 1000.0)) {
    throw SimError("DatasetOptions: goal_rate_hz / circle_rate_hz must be in [1, 1000]");
  }
  if (noisy_every < 1) throw SimError("DatasetOptions: noisy_every must be >= 1");
  if (!(control_noise_std_mps >= 0.0)) {
    throw SimError("DatasetOptions: control_noise_std_mps must be >= 0");
  }
  if (min_goal_steps < 1 || max_goal_steps < min_goal_steps || min_circle_steps < 0 ||
      max_circle_steps < min_circle_steps) {
    throw SimError("DatasetOptions: inconsistent min/max step bounds");
  }
  vehicle.validate();
  controller.validate();
  mocap.validate();
  for (const std::string& c : conditions) {
    if (!disturbance_condition(c)) {
      std::string known;
      for (const std::string& n : disturbance_condition_names()) known += " " + n;
      throw SimError("DatasetOptions: unknown disturbance condition '" + c + "' (known:" + known +
                     ")");
    }
  }
  if (flights_per_condition < 1 || flights_per_condition > 1000) {
    throw SimError("DatasetOptions: flights_per_condition must be in [1, 1000]");
  }
  whole_flight.validate();
}

std::string manifest_yaml(const DatasetOptions& o, const DatasetSummary& s) {
  std::ostringstream os;
  os << "# DVPF simulated demonstration set (dvpf_sim dataset)\n";
  os << "# seed: per-file simulator seed (world, wind, noise, mocap); min_clearance_m: -1 when\n"
        "# the world has no obstacles; steps: CSV rows (mocap dropouts leave gaps in t)\n";
  os << "format: dvpf_sim_dataset/1\n";
  os << "seed: " << o.seed << "\n";
  os << "small: " << (o.small ? "true" : "false") << "\n";
  os << "csv_columns: \"" << io::kDemoCsvHeader << "\"\n";
  os << "files:\n";
  for (const auto& e : s.entries) {
    os << "  - {file: " << e.file << ", kind: " << e.kind << ", seed: " << e.seed
       << ", world: " << e.world << ", control_noise: " << (e.control_noise ? "true" : "false")
       << ", fans: " << (e.fans ? "true" : "false") << ", steps: " << e.steps
       << ", rate_hz: " << num(e.rate_hz) << ", duration_s: " << num(e.duration_s)
       << ", mean_tracking_error_m: " << num(e.mean_tracking_error_m)
       << ", min_clearance_m: " << num(std::isfinite(e.min_clearance_m) ? e.min_clearance_m : -1.0);
    if (!e.condition.empty()) os << ", condition: " << e.condition;
    os << "}\n";
  }
  return os.str();
}

DatasetSummary generate_dataset(const DatasetOptions& options_in,
                                const std::filesystem::path& out_dir, const DatasetCallbacks& cb) {
  DatasetOptions o = options_in;
  if (o.small) {
    o.goal_demos = std::min(o.goal_demos, 3);
    o.circle_flights = std::min(o.circle_flights, 2);
    o.min_circle_steps = 0;
    o.flights_per_condition = std::min(o.flights_per_condition, 2);
    o.whole_flight.manoeuvre_s = std::min(o.whole_flight.manoeuvre_s, 15.0);
  }
  o.validate();
  std::filesystem::create_directories(out_dir / "demos");
  std::filesystem::create_directories(out_dir / "worlds");
  DatasetSummary summary;
  const int total = o.goal_demos + o.circle_flights +
                    static_cast<int>(o.conditions.size()) * o.flights_per_condition;
  int done = 0;
  auto stopped = [&] { return cb.stop && cb.stop->load(); };
  auto warn = [&](const std::string& m) {
    if (cb.warn) cb.warn(m);
  };

  // Goal-directed demonstrations in random obstacle worlds.
  for (int i = 0; i < o.goal_demos; ++i) {
    const std::uint64_t item_seed = detail::mix_seed(o.seed, 1000 + static_cast<std::uint64_t>(i));
    std::mt19937_64 rng(item_seed);
    const bool noisy = (i % o.noisy_every) == 0;
    bool ok = false;
    for (int attempt = 0; attempt < kMaxAttempts && !ok; ++attempt) {
      if (stopped()) break;
      const std::uint64_t seed =
          detail::mix_seed(item_seed, static_cast<std::uint64_t>(attempt)) & kSeedMask;
      World world = generate_world(o.world_generator, seed);
      world.name = indexed("goal", i, "");
      GoalExpertParams gp;
      gp.rate_hz = o.goal_rate_hz;
      gp.cruise_speed_mps = detail::uniform(rng, 0.4, 0.9);
      gp.max_steps = o.max_goal_steps;
      SimulatorConfig sc;
      sc.vehicle = o.vehicle;
      sc.controller = o.controller;
      sc.mocap = o.mocap;
      sc.control_noise.std_mps = noisy ? o.control_noise_std_mps : 0.0;
      sc.world = world;
      sc.seed = seed;
      sc.initial_p_W_m = *world.start_m;
      sc.initial_yaw_rad = detail::uniform(rng, -kPi, kPi);
      sc.start_hovering = true;
      Simulator sim(sc);
      auto demo = fly_to_goal(sim, gp, cb.stop);
      if (stopped()) break;
      const int steps = demo ? static_cast<int>(demo->samples.size()) : 0;
      if (!demo || !demo->completed || demo->collided || steps < o.min_goal_steps ||
          steps > o.max_goal_steps) {
        warn("goal demo " + std::to_string(i) + " attempt " + std::to_string(attempt) +
             " rejected (" +
             (!demo              ? std::string("no path")
              : demo->collided   ? std::string("collided")
              : !demo->completed ? std::string("goal not reached")
                                 : "steps " + std::to_string(steps)) +
             "), drawing another world");
        continue;
      }
      DatasetEntry e;
      e.file = "demos/" + indexed("goal", i, ".csv");
      e.world = "worlds/" + indexed("goal", i, ".yaml");
      e.kind = "goal_directed";
      e.seed = seed;
      e.control_noise = noisy;
      e.fans = false;
      e.steps = demo->samples.size();
      e.rate_hz = demo->rate_hz;
      e.duration_s = demo->samples.back().t_s;
      e.mean_tracking_error_m = demo->mean_tracking_error_m;
      e.min_clearance_m = demo->min_clearance_m;
      save_world(world, out_dir / e.world);
      save_demonstration_csv(*demo, out_dir / e.file);
      summary.entries.push_back(e);
      ok = true;
      if (cb.progress) cb.progress(++done, total, e.file);
    }
    if (stopped()) {
      summary.cancelled = true;
      return summary;
    }
    if (!ok)
      throw SimError("generate_dataset: goal demo " + std::to_string(i) + " failed " +
                     std::to_string(kMaxAttempts) + " attempts");
  }

  // Circle flights: first half horizontal, second half vertical; odd indices with fans.
  for (int i = 0; i < o.circle_flights; ++i) {
    const std::uint64_t seed =
        detail::mix_seed(o.seed, 5000 + static_cast<std::uint64_t>(i)) & kSeedMask;
    std::mt19937_64 rng(seed);
    const bool vertical = o.circle_flights == 1 ? false : i >= o.circle_flights / 2;
    const bool fans = (i % 2) == 1;
    World world;
    world.name = indexed("circle", i, "");
    if (fans) world.fans = random_fans(rng, world.arena);
    CircleExpertParams cp;
    cp.rate_hz = o.circle_rate_hz;
    if (!vertical) {
      cp.plane = CirclePlane::kHorizontal;
      cp.radius_m = detail::uniform(rng, 1.55, 1.8);
      cp.speed_mps = detail::uniform(rng, 1.1, 1.6);
      cp.center_W_m = Eigen::Vector3d(-0.1, -0.1, detail::uniform(rng, 0.7, 0.85));
      cp.yaw_offset_rad = detail::uniform(rng, -0.3, 0.3);
      cp.laps = detail::uniform_int(rng, 2, 5);
      cp.land_on_circle = true;
    } else {
      cp.plane = CirclePlane::kVertical;
      cp.radius_m = detail::uniform(rng, 0.6, 0.75);
      cp.speed_mps = detail::uniform(rng, 0.8, 1.1);
      cp.center_W_m =
          Eigen::Vector3d(detail::uniform(rng, -0.5, 0.5), detail::uniform(rng, -0.5, 0.5), 1.0);
      cp.plane_heading_rad = detail::uniform(rng, -kPi, kPi);
      cp.yaw_mode = YawMode::kFixed;
      cp.fixed_yaw_rad = wrap_angle(cp.plane_heading_rad + 0.5 * kPi);
      cp.laps = detail::uniform_int(rng, 3, 8);
    }
    cp.clockwise = detail::uniform01(rng) < 0.7;
    if (o.small) {
      cp.laps = 1;
      cp.radius_m *= 0.6;
    }
    auto expected_steps = [&](const CircleExpertParams& p) {
      return CircleTrajectory(p, 0.0).duration_s() * p.rate_hz;
    };
    while (cp.laps > 1 && expected_steps(cp) > 0.98 * o.max_circle_steps) --cp.laps;
    while (expected_steps(cp) < 1.02 * o.min_circle_steps && cp.laps < 1000) ++cp.laps;

    SimulatorConfig sc;
    sc.vehicle = o.vehicle;
    sc.controller = o.controller;
    sc.mocap = o.mocap;
    sc.world = world;
    sc.seed = seed;
    sc.initial_p_W_m = Eigen::Vector3d(cp.center_W_m.x(), cp.center_W_m.y(), 0.0);
    sc.initial_yaw_rad = detail::uniform(rng, -kPi, kPi);
    Simulator sim(sc);
    const Demonstration demo = fly_circle(sim, cp, cb.stop);
    if (stopped()) {
      summary.cancelled = true;
      return summary;
    }
    if (!demo.completed || demo.collided) {
      throw SimError("generate_dataset: circle flight " + std::to_string(i) +
                     (demo.collided ? " collided" : " did not land"));
    }
    DatasetEntry e;
    e.file = "demos/" + indexed("circle", i, ".csv");
    e.world = "worlds/" + indexed("circle", i, ".yaml");
    e.kind = vertical ? "circle_vertical" : "circle_horizontal";
    e.seed = seed;
    e.fans = fans;
    e.steps = demo.samples.size();
    e.rate_hz = demo.rate_hz;
    e.duration_s = demo.samples.empty() ? 0.0 : demo.samples.back().t_s;
    e.mean_tracking_error_m = demo.mean_tracking_error_m;
    e.min_clearance_m = demo.min_clearance_m;
    save_world(world, out_dir / e.world);
    save_demonstration_csv(demo, out_dir / e.file);
    summary.entries.push_back(e);
    if (cb.progress) cb.progress(++done, total, e.file);
  }
  // Whole flights per disturbance condition.
  for (std::size_t ci = 0; ci < o.conditions.size(); ++ci) {
    const DisturbanceCondition cond = *disturbance_condition(o.conditions[ci]);
    for (int i = 0; i < o.flights_per_condition; ++i) {
      // The seed depends on the condition's name, not its position in the list, so a flight
      // is the same whichever other conditions are generated beside it.
      std::uint64_t name_hash = 1469598103934665603ULL;
      for (const char ch : cond.name)
        name_hash = (name_hash ^ static_cast<unsigned char>(ch)) * 1099511628211ULL;
      const std::uint64_t base_seed = detail::mix_seed(detail::mix_seed(o.seed, name_hash),
                                                       9000 + static_cast<std::uint64_t>(i));
      // A flight whose noise or lag carries it out of the arena is flown again with the next
      // attempt's seed (as goal demos redraw their world).
      Demonstration demo;
      std::uint64_t seed = 0;
      for (int attempt = 0; attempt < kMaxAttempts; ++attempt) {
        seed = (attempt == 0 ? base_seed
                             : detail::mix_seed(base_seed, static_cast<std::uint64_t>(attempt))) &
               kSeedMask;
        demo = fly_condition_flight(o, cond, seed, cb.stop);
        if (stopped() || (demo.completed && !demo.collided)) break;
        warn(cond.name + " flight " + std::to_string(i) + " attempt " + std::to_string(attempt) +
             (demo.collided ? " collided" : " did not land") + ", flying it again");
      }
      if (stopped()) {
        summary.cancelled = true;
        return summary;
      }
      if (!demo.completed || demo.collided) {
        throw SimError("generate_dataset: " + cond.name + " flight " + std::to_string(i) +
                       " failed " + std::to_string(kMaxAttempts) + " attempts");
      }
      DatasetEntry e;
      e.file = "demos/" + indexed(cond.name.c_str(), i, ".csv");
      e.world = "worlds/" + indexed(cond.name.c_str(), i, ".yaml");
      e.kind = "whole_flight";
      e.seed = seed;
      e.control_noise = cond.noise.std_mps > 0.0;
      e.fans = false;
      e.condition = cond.name;
      e.steps = demo.samples.size();
      e.rate_hz = demo.rate_hz;
      e.duration_s = demo.samples.empty() ? 0.0 : demo.samples.back().t_s;
      e.min_clearance_m = demo.min_clearance_m;
      World world;
      world.name = indexed(cond.name.c_str(), i, "");
      save_world(world, out_dir / e.world);
      save_demonstration_csv(demo, out_dir / e.file);
      summary.entries.push_back(e);
      if (cb.progress) cb.progress(++done, total, e.file);
    }
  }
  write_text(out_dir / "manifest.yaml", manifest_yaml(o, summary));
  return summary;
}

}  // namespace dvpf::sim
