#include "dvpf/reward_net/goal_task.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "dvpf/core/duration.hpp"
#include "dvpf/core/rollout.hpp"
#include "dvpf/core/transition_metrics.hpp"
#include "dvpf/sim/goal_expert.hpp"
#include "dvpf/sim/simulator.hpp"

namespace dvpf::reward_net {

sim::RgbdCameraParams GoalTaskOptions::default_camera() {
  sim::RgbdCameraParams p;
  p.express_in_world = true;
  return p;
}

core::Lattice goal_lattice(const GoalTaskOptions& options) {
  return core::Lattice(options.lattice);
}

core::TransitionModel goal_transition_model(const GoalTaskOptions& options) {
  std::array<core::Kernel, core::kNumActions> kernels{};
  for (int j = 0; j < core::kNumActions; ++j) {
    Eigen::Vector4d offset = Eigen::Vector4d::Zero();
    offset[core::action_axis(j)] = core::action_sign(j) * options.move_probability;
    kernels[static_cast<std::size_t>(j)] = core::fractional_shift_kernel(offset);
  }
  return core::TransitionModel::from_kernels(kernels);
}

core::ActionBasis goal_basis(const GoalTaskOptions& options) {
  return core::ActionBasis(core::ActionScale::from_lattice(goal_lattice(options), options.dt_s));
}

core::Demonstration to_core_demonstration(const sim::Demonstration& demo, double dt_s) {
  core::Demonstration out;
  out.dt_s = dt_s;
  const auto window =
      std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(dt_s * demo.rate_hz)));
  const auto& s = demo.samples;
  for (std::size_t t = 0; t + window < s.size(); t += window) {
    out.state.push_back(core::State4(s[t].p_W_m.x(), s[t].p_W_m.y(), s[t].p_W_m.z(), 0.0));
    Eigen::Vector3d v = Eigen::Vector3d::Zero();
    for (std::size_t k = t; k < t + window; ++k) v += s[k].command.v_W_mps;
    v /= static_cast<double>(window);
    out.action.push_back(core::Velocity4(v.x(), v.y(), v.z(), 0.0));
    if (t + 2 * window >= s.size()) {
      const auto& e = s[t + window];
      out.state.push_back(core::State4(e.p_W_m.x(), e.p_W_m.y(), e.p_W_m.z(), 0.0));
    }
  }
  return out;
}

FeatureGrid world_features(const GoalTaskOptions& options, const sim::World& world,
                           std::uint64_t seed, ColorMap* map_out) {
  const sim::RgbdCamera camera(options.camera);
  ColorMap map(options.map);
  pcl::PointCloud<pcl::PointXYZRGB> cloud;
  for (int i = 0; i < options.clouds_per_world; ++i) {
    camera.render(world, std::nullopt, 0.0, seed * 7919 + static_cast<std::uint64_t>(i), cloud);
    map.insert_cloud(cloud, options.camera.p_W_m);
  }
  FeatureGrid g = lattice_features(map, goal_lattice(options));
  if (map_out != nullptr) *map_out = std::move(map);
  return g;
}

namespace {
sim::SimulatorConfig sim_config(const sim::World& world, const Eigen::Vector3d& start,
                                std::uint64_t seed) {
  sim::SimulatorConfig sc;
  sc.world = world;
  sc.seed = seed;
  sc.initial_p_W_m = start;
  sc.start_hovering = true;
  return sc;
}
}  // namespace

GoalWorld make_goal_world(const GoalTaskOptions& options, std::uint64_t seed, bool with_demo) {
  constexpr int kAttempts = 20;
  for (int attempt = 0; attempt < kAttempts; ++attempt) {
    const std::uint64_t s = seed + static_cast<std::uint64_t>(attempt) * 1'000'003ULL;
    GoalWorld w;
    w.seed = s;
    w.world = sim::generate_world(options.generator, s);
    sim::GoalExpertParams gp;
    gp.cruise_speed_mps = options.cruise_speed_mps;
    sim::Simulator simulator(sim_config(w.world, *w.world.start_m, s));
    const auto demo = sim::fly_to_goal(simulator, gp);
    if (!demo || !demo->completed || demo->collided) continue;
    if (with_demo) {
      w.demos.push_back(to_core_demonstration(*demo, options.dt_s));
      std::mt19937_64 rng(s ^ 0x9e3779b97f4a7c15ULL);
      const auto& a = w.world.arena;
      std::uniform_real_distribution<double> ux(a.min_m.x() + 0.6, a.max_m.x() - 0.6);
      std::uniform_real_distribution<double> uy(a.min_m.y() + 0.6, a.max_m.y() - 0.6);
      std::uniform_real_distribution<double> uz(options.generator.min_altitude_m,
                                                options.generator.max_altitude_m);
      for (int k = 1, tries = 0;
           k < options.demos_per_world && tries < 20 * options.demos_per_world; ++tries) {
        const Eigen::Vector3d start(ux(rng), uy(rng), uz(rng));
        if (w.world.obstacle_distance_m(start) < 0.5 ||
            (start - w.world.goal->center_m).norm() < 1.5) {
          continue;
        }
        sim::Simulator extra(sim_config(w.world, start, s + static_cast<std::uint64_t>(k)));
        const auto d = sim::fly_to_goal(extra, gp);
        if (!d || !d->completed || d->collided) continue;
        w.demos.push_back(to_core_demonstration(*d, options.dt_s));
        ++k;
      }
    }
    w.features = world_features(options, w.world, s);
    return w;
  }
  throw std::runtime_error("make_goal_world: no flyable world from seed " + std::to_string(seed));
}

std::vector<float> handcrafted_reward(const FeatureGrid& f, const core::Lattice& lattice,
                                      double goal_reward, double obstacle_penalty) {
  const std::size_t n = lattice.size();
  const std::size_t n3 = f.cells();
  std::vector<float> r(core::kNumActions * n, 0.0F);
  for (int iz = 0; iz < f.nz; ++iz) {
    for (int iy = 0; iy < f.ny; ++iy) {
      for (int ix = 0; ix < f.nx; ++ix) {
        double v = 0.0;
        const float occ = f.at(kOccupancy, ix, iy, iz);
        const bool red = f.at(kRed, ix, iy, iz) > 0.6F && f.at(kGreen, ix, iy, iz) < 0.3F &&
                         f.at(kBlue, ix, iy, iz) < 0.3F;
        if (red) {
          v = goal_reward;
        } else if (occ > 0.5F) {
          v = -obstacle_penalty * static_cast<double>(occ);
        }
        const std::size_t c3 = (static_cast<std::size_t>(iz) * f.ny + iy) * f.nx + ix;
        for (int a = 0; a < core::kNumActions; ++a) {
          for (int yaw = 0; yaw < lattice.nyaw(); ++yaw) {
            r[static_cast<std::size_t>(a) * n + static_cast<std::size_t>(yaw) * n3 + c3] =
                static_cast<float>(v);
          }
        }
      }
    }
  }
  return r;
}

void GoalScore::add(const GoalScore& o) {
  const double na = static_cast<double>(rollouts), nb = static_cast<double>(o.rollouts);
  if (na + nb == 0.0) return;
  const auto mix = [&](double a, double b) { return (a * na + b * nb) / (na + nb); };
  distance_m = mix(distance_m, o.distance_m);
  distance = mix(distance, o.distance);
  success = mix(success, o.success);
  success_tight = mix(success_tight, o.success_tight);
  collision_rate = mix(collision_rate, o.collision_rate);
  rollouts += o.rollouts;
}

GoalScore evaluate_goal_policy(core::VelocityPolicy& policy, const GoalWorld& world,
                               const GoalTaskOptions& options, int starts, std::uint64_t seed) {
  if (!world.world.goal || !world.world.start_m) {
    throw std::invalid_argument("evaluate_goal_policy: the world has no goal or start");
  }
  const core::Lattice lattice = goal_lattice(options);
  const double extent = std::min(lattice.spec().x.max_m - lattice.spec().x.min_m,
                                 lattice.spec().y.max_m - lattice.spec().y.min_m);
  const Eigen::Vector3d goal = world.world.goal->center_m;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, options.start_noise_m);
  const auto steps =
      static_cast<std::size_t>(std::lround(options.rollout_duration_s / options.dt_s));
  const std::int64_t dt_ns = core::to_nanos(options.dt_s);
  GoalScore score;
  for (int k = 0; k < starts; ++k) {
    Eigen::Vector3d start = *world.world.start_m;
    if (k > 0) {
      for (int tries = 0; tries < 50; ++tries) {
        const Eigen::Vector3d c = *world.world.start_m + Eigen::Vector3d(noise(rng), noise(rng), 0);
        if (!world.world.in_collision(c, 0.3)) {
          start = c;
          break;
        }
      }
    }
    sim::Simulator simulator(sim_config(world.world, start, seed + static_cast<std::uint64_t>(k)));
    simulator.set_mode(sim::FlightMode::kVelocity);
    core::State4 s(start.x(), start.y(), start.z(), 0.0);
    policy.reset(s);
    bool collided = false;
    for (std::size_t t = 0; t < steps && !collided; ++t) {
      core::Velocity4 cmd = policy.command(s);
      Eigen::Vector3d v = cmd.head<3>();
      if (!v.allFinite()) v.setZero();
      const double speed = v.norm();
      if (speed > options.max_command_speed_mps) v *= options.max_command_speed_mps / speed;
      sim::VelocityCommand c;
      c.v_W_mps = v;
      c.yaw_rate_radps = 0.0;
      simulator.set_velocity_command(c);
      simulator.step(dt_ns);
      const auto& p = simulator.true_state().p_W_m;
      s = core::State4(p.x(), p.y(), p.z(), 0.0);
      collided = simulator.status().collided;
    }
    const double d = (s.head<3>() - goal).norm();
    GoalScore one;
    one.distance_m = d;
    one.distance = d / extent;
    one.success = d <= options.success_radius_m ? 1.0 : 0.0;
    one.success_tight = d <= options.tight_success_radius_m ? 1.0 : 0.0;
    one.collision_rate = collided ? 1.0 : 0.0;
    one.rollouts = 1;
    score.add(one);
  }
  return score;
}

}  // namespace dvpf::reward_net
