// The goal-directed task of the paper's Table 3: seeded obstacle worlds with a red goal, the
// expert's demonstrations, the third-person camera's map features, the planning lattice and
// its transition model, the hand-written reward baseline, and rollouts on the simulator.
#pragma once

#include <atomic>
#include <cstdint>
#include <vector>

#include "dvpf/core/action_basis.hpp"
#include "dvpf/core/demonstration.hpp"
#include "dvpf/core/lattice.hpp"
#include "dvpf/core/qmdp_policy.hpp"
#include "dvpf/core/transition_model.hpp"
#include "dvpf/reward_net/color_map.hpp"
#include "dvpf/sim/demonstration.hpp"
#include "dvpf/sim/rgbd_camera.hpp"
#include "dvpf/sim/world_generator.hpp"

namespace dvpf::reward_net {

struct GoalTaskOptions {
  /// The default arena (5 x 5 x 2 m) on the default x, y, z lattice; 3 yaw bins (the minimum:
  /// the goal task ignores heading, R is shared over yaw).
  core::LatticeSpec lattice{{-2.5, 2.5, 34}, {-2.5, 2.5, 34}, {0.0, 2.0, 14}, 3};
  /// Planning / demonstration step [s] (the 50 Hz expert rows are averaged over it).
  double dt_s = 0.24;
  /// Transition model: a basis action moves one cell along its axis with this probability.
  double move_probability = 0.9;
  sim::WorldGeneratorParams generator;
  sim::RgbdCameraParams camera = default_camera();
  ColorMapOptions map;
  /// Clouds integrated per world (distinct noise seeds; the static third-person camera).
  int clouds_per_world = 1;
  /// Demonstration steps slower than this [m/s] are not trained on.
  double min_speed_mps = 0.05;
  /// Expert demonstrations per world: the first from the world's start, the others from
  /// random collision-free starts (seeded by the world's seed).
  int demos_per_world = 1;
  /// Expert cruise speed [m/s].
  double cruise_speed_mps = 0.6;
  /// Success radii around the goal centre [m] (0.1 and 0.05 of the 5 m arena).
  double success_radius_m = 0.5;
  double tight_success_radius_m = 0.25;
  /// Rollout length [s], start perturbation [m] and the command speed cap [m/s].
  double rollout_duration_s = 30.0;
  double start_noise_m = 0.3;
  double max_command_speed_mps = 1.0;

  static sim::RgbdCameraParams default_camera();
};

/// One world and what the learner sees of it.
struct GoalWorld {
  std::uint64_t seed = 0;  ///< the generator seed that produced `world`
  sim::World world;
  std::vector<core::Demonstration> demos;
  FeatureGrid features;
};

core::Lattice goal_lattice(const GoalTaskOptions& options);
/// action j moves one cell along its axis (yaw for j >= 6) with move_probability, else stays.
core::TransitionModel goal_transition_model(const GoalTaskOptions& options);
core::ActionBasis goal_basis(const GoalTaskOptions& options);

/// The expert's 50 Hz flight averaged onto dt_s steps: state = the pose at the start of each
/// window (yaw set to 0: the task ignores heading), action = the mean commanded velocity over
/// the window (yaw rate 0).
core::Demonstration to_core_demonstration(const sim::Demonstration& demo, double dt_s);

/// Renders the world with the camera (without the vehicle), integrates the clouds into a
/// ColorMap and samples it on the lattice.
FeatureGrid world_features(const GoalTaskOptions& options, const sim::World& world,
                           std::uint64_t seed, ColorMap* map_out = nullptr);

/// A world from `seed`: redraws (seed, seed + 1'000'003, ...) until the expert reaches the
/// goal, flies demos_per_world demonstrations (when with_demo) and builds the features.
/// Deterministic.
GoalWorld make_goal_world(const GoalTaskOptions& options, std::uint64_t seed, bool with_demo);

/// The baseline a roboticist would write first: R(s, a) = goal_reward where the cell looks red
/// (red > 0.6, green and blue < 0.3), minus obstacle_penalty * occupancy where occupied
/// (> 0.5), the same for every action and yaw. 8 * lattice.size(), action-major.
std::vector<float> handcrafted_reward(const FeatureGrid& features, const core::Lattice& lattice,
                                      double goal_reward = 1.0, double obstacle_penalty = 1.0);

struct GoalScore {
  double distance_m = 0.0;     ///< mean final distance to the goal centre
  double distance = 0.0;       ///< the same / the lattice's smallest horizontal extent
  double success = 0.0;        ///< fraction ending within success_radius_m
  double success_tight = 0.0;  ///< within tight_success_radius_m
  double collision_rate = 0.0;
  std::size_t rollouts = 0;
  void add(const GoalScore& other);  ///< rollout-weighted mean
};

/// Flies `policy` on the simulator from `starts` start positions near the world's start
/// (the first unperturbed, the others + N(0, start_noise_m^2) in x, y, collision free; seeded),
/// for rollout_duration_s at steps of dt_s; a collision ends the rollout where it happened.
GoalScore evaluate_goal_policy(core::VelocityPolicy& policy, const GoalWorld& world,
                               const GoalTaskOptions& options, int starts, std::uint64_t seed);

}  // namespace dvpf::reward_net
