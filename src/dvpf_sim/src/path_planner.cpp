#include "dvpf/sim/path_planner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <string>

#include "dvpf/sim/error.hpp"

namespace dvpf::sim {

// GCC 12 reports a false "null pointer dereference" inside Eigen's assignment into vector
// storage here (the vector is never empty); silenced for this function only.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wnull-dereference"
std::optional<std::vector<Eigen::Vector3d>> astar(const OccupancyGrid& grid,
                                                  const Eigen::Vector3d& start,
                                                  const Eigen::Vector3d& goal) {
  const auto s = grid.index_of(start);
  const auto g = grid.index_of(goal);
  if (grid.occupied(s) || grid.occupied(g)) return std::nullopt;
  const auto& n = grid.size();
  const std::size_t cells = static_cast<std::size_t>(n[0]) * static_cast<std::size_t>(n[1]) *
                            static_cast<std::size_t>(n[2]);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<double> cost(cells, kInf);
  std::vector<std::int64_t> parent(cells, -1);
  std::vector<std::uint8_t> closed(cells, 0);
  using Entry = std::pair<double, std::size_t>;  // (f, flat), ties broken by flat index
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  const double res = grid.resolution_m();
  auto h = [&](const OccupancyGrid::Index& i) {
    const double dx = i[0] - g[0], dy = i[1] - g[1], dz = i[2] - g[2];
    return res * std::sqrt(dx * dx + dy * dy + dz * dz);
  };
  auto unflat = [&](std::size_t f) {
    const int x = static_cast<int>(f % static_cast<std::size_t>(n[0]));
    const int y =
        static_cast<int>((f / static_cast<std::size_t>(n[0])) % static_cast<std::size_t>(n[1]));
    const int z =
        static_cast<int>(f / (static_cast<std::size_t>(n[0]) * static_cast<std::size_t>(n[1])));
    return OccupancyGrid::Index{x, y, z};
  };
  const std::size_t sf = grid.flat(s);
  const std::size_t gf = grid.flat(g);
  cost[sf] = 0.0;
  open.emplace(h(s), sf);
  while (!open.empty()) {
    const auto [f, cur] = open.top();
    open.pop();
    if (closed[cur]) continue;
    closed[cur] = 1;
    if (cur == gf) break;
    const auto ci = unflat(cur);
    for (int dz = -1; dz <= 1; ++dz) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          if (!dx && !dy && !dz) continue;
          const OccupancyGrid::Index ni{ci[0] + dx, ci[1] + dy, ci[2] + dz};
          if (grid.occupied(ni)) continue;
          const std::size_t nf = grid.flat(ni);
          if (closed[nf]) continue;
          const double c =
              cost[cur] + res * std::sqrt(static_cast<double>(dx * dx + dy * dy + dz * dz));
          if (c < cost[nf]) {
            cost[nf] = c;
            parent[nf] = static_cast<std::int64_t>(cur);
            open.emplace(c + h(ni), nf);
          }
        }
      }
    }
  }
  if (!closed[gf]) return std::nullopt;
  std::vector<std::size_t> chain;
  for (std::int64_t f = static_cast<std::int64_t>(gf); f >= 0;
       f = parent[static_cast<std::size_t>(f)]) {
    chain.push_back(static_cast<std::size_t>(f));
  }
  std::reverse(chain.begin(), chain.end());
  // Exact start and goal at the ends; cell centres between.
  const std::size_t count = std::max<std::size_t>(2, chain.size());
  std::vector<Eigen::Vector3d> path(count, goal);
  path[0] = start;
  for (std::size_t k = 1; k + 1 < chain.size(); ++k) path[k] = grid.center_of(unflat(chain[k]));
  return path;
}
#pragma GCC diagnostic pop

std::optional<std::vector<Eigen::Vector3d>> plan_path(const World& world,
                                                      const Eigen::Vector3d& start,
                                                      const Eigen::Vector3d& goal,
                                                      const PlannerParams& params) {
  const OccupancyGrid grid(world, params.resolution_m, params.inflation_m);
  auto raw = astar(grid, start, goal);
  if (!raw) return std::nullopt;
  // Line-of-sight shortcuts (greedy: farthest visible waypoint).
  std::vector<Eigen::Vector3d> path{raw->front()};
  std::size_t i = 0;
  while (i + 1 < raw->size()) {
    std::size_t j = raw->size() - 1;
    while (j > i + 1 && !world.segment_free((*raw)[i], (*raw)[j], params.inflation_m)) --j;
    path.push_back((*raw)[j]);
    i = j;
  }
  // Chaikin corner cutting, accepted only where it stays clear.
  for (int it = 0; it < params.smoothing_iterations && path.size() > 2; ++it) {
    std::vector<Eigen::Vector3d> out{path.front()};
    for (std::size_t k = 0; k + 1 < path.size(); ++k) {
      const Eigen::Vector3d q = 0.75 * path[k] + 0.25 * path[k + 1];
      const Eigen::Vector3d r = 0.25 * path[k] + 0.75 * path[k + 1];
      if (k > 0) out.push_back(q);
      if (k + 2 < path.size()) out.push_back(r);
    }
    out.push_back(path.back());
    bool ok = true;
    for (std::size_t k = 0; k + 1 < out.size() && ok; ++k) {
      ok = world.segment_free(out[k], out[k + 1], params.check_radius_m);
    }
    if (!ok) break;
    path = std::move(out);
  }
  return path;
}

PolylineTrajectory::PolylineTrajectory(std::vector<Eigen::Vector3d> points, double speed_mps,
                                       double accel_mps2)
    : points_(std::move(points)), speed_mps_(speed_mps), accel_mps2_(accel_mps2) {
  if (points_.size() < 2 || !(speed_mps > 0.0) || !(accel_mps2 > 0.0)) {
    throw SimError("PolylineTrajectory: need >= 2 points and positive speed/accel, got " +
                   std::to_string(points_.size()) + " points");
  }
  cumulative_m_.push_back(0.0);
  for (std::size_t i = 1; i < points_.size(); ++i) {
    cumulative_m_.push_back(cumulative_m_.back() + (points_[i] - points_[i - 1]).norm());
  }
  length_m_ = cumulative_m_.back();
  // Reduce the cruise speed when the path is too short to reach it.
  speed_mps_ = std::min(speed_mps_, std::sqrt(std::max(length_m_, 1e-9) * accel_mps2_));
  ramp_s_ = speed_mps_ / accel_mps2_;
  duration_s_ = length_m_ / speed_mps_ + ramp_s_;
}

double PolylineTrajectory::arc_length_at(double t, double& speed) const {
  t = std::clamp(t, 0.0, duration_s_);
  const double a = accel_mps2_;
  if (t < ramp_s_) {
    speed = a * t;
    return 0.5 * a * t * t;
  }
  if (t > duration_s_ - ramp_s_) {
    const double r = duration_s_ - t;
    speed = a * r;
    return length_m_ - 0.5 * a * r * r;
  }
  speed = speed_mps_;
  return 0.5 * a * ramp_s_ * ramp_s_ + speed_mps_ * (t - ramp_s_);
}

void PolylineTrajectory::sample(double t_s, Eigen::Vector3d& p, Eigen::Vector3d& v) const {
  double speed = 0.0;
  const double s = std::clamp(arc_length_at(t_s, speed), 0.0, length_m_);
  auto it = std::upper_bound(cumulative_m_.begin(), cumulative_m_.end(), s);
  std::size_t k = static_cast<std::size_t>(std::distance(cumulative_m_.begin(), it));
  k = std::clamp<std::size_t>(k, 1, points_.size() - 1);
  const double seg = cumulative_m_[k] - cumulative_m_[k - 1];
  const Eigen::Vector3d dir =
      seg > 1e-12 ? Eigen::Vector3d((points_[k] - points_[k - 1]) / seg) : Eigen::Vector3d::Zero();
  p = points_[k - 1] + (s - cumulative_m_[k - 1]) * dir;
  v = speed * dir;
}

}  // namespace dvpf::sim
