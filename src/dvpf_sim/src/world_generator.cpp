#include "dvpf/sim/world_generator.hpp"

#include <array>
#include <cmath>
#include <random>
#include <string>

#include "dvpf/sim/error.hpp"
#include "random.hpp"

namespace dvpf::sim {
namespace {

constexpr std::array<Color, 6> kPalette{Color{40, 90, 200},  Color{60, 170, 60},
                                        Color{230, 200, 40}, Color{150, 80, 200},
                                        Color{40, 190, 190}, Color{230, 130, 30}};

Eigen::Vector3d random_point(std::mt19937_64& rng, const WorldGeneratorParams& p) {
  const double m = p.clearance_m;
  return Eigen::Vector3d(detail::uniform(rng, p.arena.min_m.x() + m, p.arena.max_m.x() - m),
                         detail::uniform(rng, p.arena.min_m.y() + m, p.arena.max_m.y() - m),
                         detail::uniform(rng, p.min_altitude_m, p.max_altitude_m));
}

}  // namespace

World generate_world(const WorldGeneratorParams& p, std::uint64_t seed) {
  if (p.min_cylinders < 0 || p.max_cylinders < p.min_cylinders || p.min_cuboids < 0 ||
      p.max_cuboids < p.min_cuboids || !(p.min_radius_m > 0.0) ||
      !(p.max_radius_m >= p.min_radius_m)) {
    throw SimError("generate_world: inconsistent WorldGeneratorParams counts or radii");
  }
  std::mt19937_64 rng(detail::mix_seed(seed, 0x574F524C));
  World w;
  w.name = "random_" + std::to_string(seed);
  w.arena = p.arena;

  // Start and goal far apart.
  Eigen::Vector3d start = random_point(rng, p);
  Eigen::Vector3d goal = random_point(rng, p);
  for (int i = 0; i < 1000 && (goal - start).head<2>().norm() < p.min_start_goal_distance_m; ++i) {
    goal = random_point(rng, p);
  }
  w.start_m = start;
  w.goal = GoalSphere{goal, p.goal_radius_m, Color{255, 0, 0}};

  auto keeps_clear = [&](const World& candidate) {
    return candidate.obstacle_distance_m(start) >= p.clearance_m &&
           candidate.obstacle_distance_m(goal) >= p.clearance_m;
  };

  const int n_cyl = detail::uniform_int(rng, p.min_cylinders, p.max_cylinders);
  const int n_box = detail::uniform_int(rng, p.min_cuboids, p.max_cuboids);
  const double height = p.arena.max_m.z() - p.arena.min_m.z();
  for (int i = 0, tries = 0; i < n_cyl && tries < 500; ++tries) {
    Cylinder c;
    c.radius_m = detail::uniform(rng, p.min_radius_m, p.max_radius_m);
    c.center_xy_m = Eigen::Vector2d(
        detail::uniform(rng, p.arena.min_m.x() + c.radius_m, p.arena.max_m.x() - c.radius_m),
        detail::uniform(rng, p.arena.min_m.y() + c.radius_m, p.arena.max_m.y() - c.radius_m));
    c.z_min_m = p.arena.min_m.z();
    c.z_max_m = p.arena.min_m.z() + height * (detail::uniform01(rng) < 0.7 ? 1.0 : 0.6);
    c.color = kPalette[static_cast<std::size_t>(detail::uniform_int(rng, 0, 5))];
    World candidate = w;
    candidate.cylinders.push_back(c);
    if (!keeps_clear(candidate)) continue;
    w = std::move(candidate);
    ++i;
  }
  for (int i = 0, tries = 0; i < n_box && tries < 500; ++tries) {
    Cuboid b;
    b.half_extent_m = Eigen::Vector3d(detail::uniform(rng, p.min_radius_m, p.max_radius_m),
                                      detail::uniform(rng, p.min_radius_m, p.max_radius_m),
                                      0.5 * height * (detail::uniform01(rng) < 0.5 ? 1.0 : 0.5));
    b.center_m = Eigen::Vector3d(detail::uniform(rng, p.arena.min_m.x() + b.half_extent_m.x(),
                                                 p.arena.max_m.x() - b.half_extent_m.x()),
                                 detail::uniform(rng, p.arena.min_m.y() + b.half_extent_m.y(),
                                                 p.arena.max_m.y() - b.half_extent_m.y()),
                                 p.arena.min_m.z() + b.half_extent_m.z());
    b.color = kPalette[static_cast<std::size_t>(detail::uniform_int(rng, 0, 5))];
    World candidate = w;
    candidate.cuboids.push_back(b);
    if (!keeps_clear(candidate)) continue;
    w = std::move(candidate);
    ++i;
  }
  return w;
}

}  // namespace dvpf::sim
