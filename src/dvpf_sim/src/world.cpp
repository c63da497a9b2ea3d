#include "dvpf/sim/world.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include "dvpf/sim/error.hpp"

namespace dvpf::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

[[noreturn]] void fail(const std::string& field, const std::string& what) {
  throw SimError("World: " + field + ": " + what);
}

void need(bool ok, const std::string& field, double value, const char* what) {
  if (!ok) {
    std::ostringstream os;
    os << what << ", got " << value;
    fail(field, os.str());
  }
}

double cylinder_distance(const Cylinder& c, const Eigen::Vector3d& p) {
  const double dr = (p.head<2>() - c.center_xy_m).norm() - c.radius_m;
  const double mid = 0.5 * (c.z_min_m + c.z_max_m);
  const double dz = std::abs(p.z() - mid) - 0.5 * (c.z_max_m - c.z_min_m);
  const double outside = std::hypot(std::max(dr, 0.0), std::max(dz, 0.0));
  return outside + std::min(std::max(dr, dz), 0.0);
}

double cuboid_distance(const Cuboid& b, const Eigen::Vector3d& p) {
  const Eigen::Vector3d q = (p - b.center_m).cwiseAbs() - b.half_extent_m;
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

// Slab test for an axis-aligned box; returns entry t and normal.
std::optional<std::pair<double, Eigen::Vector3d>> ray_box(const Eigen::Vector3d& o,
                                                          const Eigen::Vector3d& d,
                                                          const Eigen::Vector3d& lo,
                                                          const Eigen::Vector3d& hi) {
  double t0 = -kInf;
  double t1 = kInf;
  int axis = 0;
  double sign = 1.0;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(d(i)) < 1e-12) {
      if (o(i) < lo(i) || o(i) > hi(i)) return std::nullopt;
      continue;
    }
    const double inv = 1.0 / d(i);
    double ta = (lo(i) - o(i)) * inv;
    double tb = (hi(i) - o(i)) * inv;
    double s = -1.0;
    if (ta > tb) {
      std::swap(ta, tb);
      s = 1.0;
    }
    if (ta > t0) {
      t0 = ta;
      axis = i;
      sign = s;
    }
    t1 = std::min(t1, tb);
    if (t0 > t1) return std::nullopt;
  }
  if (t0 <= 0.0) return std::nullopt;  // origin inside or box behind
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
  n(axis) = sign;
  return std::make_pair(t0, n);
}

std::optional<std::pair<double, Eigen::Vector3d>> ray_cylinder(const Eigen::Vector3d& o,
                                                               const Eigen::Vector3d& d,
                                                               const Cylinder& c) {
  double best = kInf;
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  // Side.
  const Eigen::Vector2d oc = o.head<2>() - c.center_xy_m;
  const double a = d.head<2>().squaredNorm();
  if (a > 1e-12) {
    const double b = oc.dot(d.head<2>());
    const double cc = oc.squaredNorm() - c.radius_m * c.radius_m;
    const double disc = b * b - a * cc;
    if (disc >= 0.0) {
      const double t = (-b - std::sqrt(disc)) / a;
      const double z = o.z() + t * d.z();
      if (t > 0.0 && z >= c.z_min_m && z <= c.z_max_m) {
        best = t;
        const Eigen::Vector2d n2 = (oc + t * d.head<2>()) / c.radius_m;
        normal = Eigen::Vector3d(n2.x(), n2.y(), 0.0);
      }
    }
  }
  // Caps.
  if (std::abs(d.z()) > 1e-12) {
    for (const double zc : {c.z_min_m, c.z_max_m}) {
      const double t = (zc - o.z()) / d.z();
      if (t > 0.0 && t < best &&
          (o.head<2>() + t * d.head<2>() - c.center_xy_m).squaredNorm() <=
              c.radius_m * c.radius_m) {
        best = t;
        normal = Eigen::Vector3d(0.0, 0.0, zc == c.z_max_m ? 1.0 : -1.0);
      }
    }
  }
  if (best == kInf) return std::nullopt;
  return std::make_pair(best, normal);
}

}  // namespace

std::optional<double> ray_sphere(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
                                 const Eigen::Vector3d& center, double radius) {
  const Eigen::Vector3d oc = origin - center;
  const double b = oc.dot(dir);
  const double c = oc.squaredNorm() - radius * radius;
  const double disc = b * b - c;
  if (disc < 0.0) return std::nullopt;
  const double s = std::sqrt(disc);
  double t = -b - s;
  if (t <= 0.0) t = -b + s;
  if (t <= 0.0) return std::nullopt;
  return t;
}

void World::validate() const {
  for (int i = 0; i < 3; ++i) {
    need(std::isfinite(arena.min_m(i)) && std::isfinite(arena.max_m(i)) &&
             arena.min_m(i) < arena.max_m(i),
         "arena", arena.max_m(i) - arena.min_m(i), "min must be below max on every axis");
  }
  for (std::size_t i = 0; i < cylinders.size(); ++i) {
    const auto& c = cylinders[i];
    const std::string f = "cylinders[" + std::to_string(i) + "]";
    need(c.center_xy_m.allFinite(), f + ".center_xy_m", c.center_xy_m.sum(), "must be finite");
    need(std::isfinite(c.radius_m) && c.radius_m > 0.0, f + ".radius_m", c.radius_m,
         "must be positive");
    need(std::isfinite(c.z_min_m) && std::isfinite(c.z_max_m) && c.z_min_m < c.z_max_m,
         f + ".z_max_m", c.z_max_m, "must be finite and above z_min_m");
  }
  for (std::size_t i = 0; i < cuboids.size(); ++i) {
    const auto& b = cuboids[i];
    const std::string f = "cuboids[" + std::to_string(i) + "]";
    need(b.center_m.allFinite(), f + ".center_m", b.center_m.sum(), "must be finite");
    need(b.half_extent_m.allFinite() && b.half_extent_m.minCoeff() > 0.0, f + ".half_extent_m",
         b.half_extent_m.minCoeff(), "must be positive");
  }
  if (goal) {
    need(goal->center_m.allFinite(), "goal.center_m", goal->center_m.sum(), "must be finite");
    need(std::isfinite(goal->radius_m) && goal->radius_m > 0.0, "goal.radius_m", goal->radius_m,
         "must be positive");
  }
  for (std::size_t i = 0; i < fans.size(); ++i) {
    const std::string f = "fans[" + std::to_string(i) + "]";
    fans[i].validate(f.c_str());
  }
}

double World::obstacle_distance_m(const Eigen::Vector3d& p) const {
  double d = kInf;
  for (const auto& c : cylinders) d = std::min(d, cylinder_distance(c, p));
  for (const auto& b : cuboids) d = std::min(d, cuboid_distance(b, p));
  return d;
}

bool World::in_collision(const Eigen::Vector3d& p, double radius_m) const {
  if (p.x() - radius_m < arena.min_m.x() || p.x() + radius_m > arena.max_m.x() ||
      p.y() - radius_m < arena.min_m.y() || p.y() + radius_m > arena.max_m.y() ||
      p.z() < arena.min_m.z() - 1e-6 || p.z() + radius_m > arena.max_m.z()) {
    return true;
  }
  return obstacle_distance_m(p) < radius_m;
}

bool World::segment_free(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                         double radius_m) const {
  const double len = (b - a).norm();
  const double step = std::max(0.01, 0.5 * radius_m);
  const int n = std::max(1, static_cast<int>(std::ceil(len / step)));
  for (int i = 0; i <= n; ++i) {
    const double s = static_cast<double>(i) / n;
    if (in_collision(a + s * (b - a), radius_m)) return false;
  }
  return true;
}

std::optional<RayHit> World::raycast(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                                     double max_t_m) const {
  RayHit hit;
  hit.t_m = max_t_m;
  bool found = false;
  // Floor: a grey checkerboard (0.5 m tiles) over the arena.
  if (d.z() < -1e-12) {
    const double t = (arena.min_m.z() - o.z()) / d.z();
    const Eigen::Vector3d p = o + t * d;
    if (t > 0.0 && t < hit.t_m && p.x() >= arena.min_m.x() && p.x() <= arena.max_m.x() &&
        p.y() >= arena.min_m.y() && p.y() <= arena.max_m.y()) {
      const int tile =
          static_cast<int>(std::floor(p.x() / 0.5)) + static_cast<int>(std::floor(p.y() / 0.5));
      const std::uint8_t v = (tile % 2 == 0) ? 150 : 110;
      hit = RayHit{t, Color{v, v, v}, Eigen::Vector3d::UnitZ()};
      found = true;
    }
  }
  for (const auto& c : cylinders) {
    if (auto r = ray_cylinder(o, d, c); r && r->first < hit.t_m) {
      hit = RayHit{r->first, c.color, r->second};
      found = true;
    }
  }
  for (const auto& b : cuboids) {
    if (auto r = ray_box(o, d, b.center_m - b.half_extent_m, b.center_m + b.half_extent_m);
        r && r->first < hit.t_m) {
      hit = RayHit{r->first, b.color, r->second};
      found = true;
    }
  }
  if (goal) {
    if (auto t = ray_sphere(o, d, goal->center_m, goal->radius_m); t && *t < hit.t_m) {
      hit = RayHit{*t, goal->color, (o + *t * d - goal->center_m).normalized()};
      found = true;
    }
  }
  if (!found) return std::nullopt;
  return hit;
}

}  // namespace dvpf::sim
