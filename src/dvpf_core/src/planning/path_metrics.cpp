#include "dvpf/core/path_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "dvpf/core/rollout.hpp"

namespace dvpf::core {
namespace {

void require_positive(const char* field, double v) {
  if (!(v > 0.0) || !std::isfinite(v)) {
    std::ostringstream os;
    os << "PathMetricOptions." << field << " = " << v << ": must be finite and > 0";
    throw std::invalid_argument(os.str());
  }
}

void require_nonempty(const char* what, std::size_t rollout, std::size_t path) {
  if (rollout == 0 || path == 0)
    throw std::invalid_argument(std::string(what) + ": empty rollout or path");
}

// Cruise altitude of a path: the 90th percentile of z (robust against a short climb spike).
double cruise_altitude(std::span<const State4> path) {
  std::vector<double> z;
  z.reserve(path.size());
  for (const State4& s : path) z.push_back(s[2]);
  const std::size_t k = std::min(z.size() - 1, static_cast<std::size_t>(0.9 * z.size()));
  std::nth_element(z.begin(), z.begin() + static_cast<std::ptrdiff_t>(k), z.end());
  return z[k];
}

double min_altitude(std::span<const State4> path) {
  double m = std::numeric_limits<double>::infinity();
  for (const State4& s : path) m = std::min(m, s[2]);
  return m;
}

bool phase_at(std::span<const State4> path, double z_end, const PathMetricOptions& o) {
  return z_end - min_altitude(path) <= o.phase_floor_m &&
         cruise_altitude(path) - z_end >= o.phase_min_rise_m;
}

}  // namespace

void PathMetricOptions::validate() const {
  require_positive("path_spacing_m", path_spacing_m);
  require_positive("on_path_m", on_path_m);
  require_positive("stuck_window_s", stuck_window_s);
  require_positive("stuck_displacement_m", stuck_displacement_m);
  require_positive("phase_floor_m", phase_floor_m);
  require_positive("phase_min_rise_m", phase_min_rise_m);
  require_positive("landing_radius_m", landing_radius_m);
  if (!(phase_fraction > 0.0 && phase_fraction < 1.0)) {
    std::ostringstream os;
    os << "PathMetricOptions.phase_fraction = " << phase_fraction << ": must be in (0, 1)";
    throw std::invalid_argument(os.str());
  }
}

std::vector<Eigen::Vector3d> decimate_path(std::span<const State4> path, double spacing_m) {
  std::vector<Eigen::Vector3d> out;
  if (path.empty()) return out;
  out.push_back(path.front().head<3>());
  for (std::size_t i = 1; i < path.size(); ++i) {
    const Eigen::Vector3d p = path[i].head<3>();
    if ((p - out.back()).norm() >= spacing_m) out.push_back(p);
  }
  const Eigen::Vector3d last = path.back().head<3>();
  if ((last - out.back()).norm() > 0.0) out.push_back(last);
  return out;
}

double path_arc_length(std::span<const State4> path, const PathMetricOptions& options) {
  options.validate();
  const std::vector<Eigen::Vector3d> pts = decimate_path(path, options.path_spacing_m);
  double len = 0.0;
  for (std::size_t i = 1; i < pts.size(); ++i) len += (pts[i] - pts[i - 1]).norm();
  return len;
}

double path_progress(std::span<const State4> rollout_states, std::span<const State4> path,
                     const PathMetricOptions& options) {
  options.validate();
  require_nonempty("path_progress", rollout_states.size(), path.size());
  const std::vector<Eigen::Vector3d> pts = decimate_path(path, options.path_spacing_m);
  if (pts.size() < 2) {
    for (const State4& s : rollout_states) {
      if ((s.head<3>() - pts.front()).norm() > options.on_path_m) return 0.0;
    }
    return 1.0;
  }
  const std::size_t segments = pts.size() - 1;
  std::vector<double> length(segments);
  double total = 0.0;
  for (std::size_t i = 0; i < segments; ++i) {
    length[i] = (pts[i + 1] - pts[i]).norm();
    total += length[i];
  }
  const double tol2 = options.on_path_m * options.on_path_m;
  // The longest in-order alignment (a weighted longest common subsequence): best[i] is the
  // most arc length of segments [0, i) matched, in order, by the rollout steps seen so far.
  // Step k matches segment i when the step ends within on_path_m of it and moves along it
  // (positive dot product); each step matches at most one segment and each segment counts
  // once. Rollout steps longer than half the path spacing are split so a fast rollout is not
  // undercounted.
  std::vector<double> best(segments + 1, 0.0), next(segments + 1, 0.0);
  const double max_step = 0.5 * options.path_spacing_m;
  const auto match = [&](const Eigen::Vector3d& p, const Eigen::Vector3d& step) {
    next[0] = 0.0;
    for (std::size_t i = 0; i < segments; ++i) {
      double v = std::max(best[i + 1], next[i]);
      const Eigen::Vector3d ab = pts[i + 1] - pts[i];
      if (step.dot(ab) > 0.0) {
        const double len_sq = ab.squaredNorm();
        const double t = std::clamp((p - pts[i]).dot(ab) / len_sq, 0.0, 1.0);
        if ((pts[i] + t * ab - p).squaredNorm() <= tol2) v = std::max(v, best[i] + length[i]);
      }
      next[i + 1] = v;
    }
    best.swap(next);
  };
  for (std::size_t k = 1; k < rollout_states.size(); ++k) {
    const Eigen::Vector3d a = rollout_states[k - 1].head<3>();
    const Eigen::Vector3d b = rollout_states[k].head<3>();
    const double d = (b - a).norm();
    if (!(d > 0.0)) continue;
    const auto pieces = static_cast<int>(std::ceil(d / max_step));
    for (int j = 1; j <= pieces; ++j) {
      match(a + (b - a) * (static_cast<double>(j) / pieces), (b - a) / pieces);
    }
  }
  return std::clamp(best[segments] / total, 0.0, 1.0);
}

double stuck_fraction(std::span<const State4> states, double dt_s,
                      const PathMetricOptions& options) {
  options.validate();
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) {
    std::ostringstream os;
    os << "stuck_fraction: dt_s " << dt_s << " must be finite and > 0";
    throw std::invalid_argument(os.str());
  }
  if (states.empty()) throw std::invalid_argument("stuck_fraction: no states");
  const auto w = std::max<std::size_t>(
      1, static_cast<std::size_t>(std::lround(options.stuck_window_s / dt_s)));
  const auto stuck = [&](std::size_t a, std::size_t b) {
    return (states[b].head<3>() - states[a].head<3>()).norm() < options.stuck_displacement_m;
  };
  if (states.size() <= w) return stuck(0, states.size() - 1) ? 1.0 : 0.0;
  std::size_t n = 0, count = 0;
  for (std::size_t t = 0; t + w < states.size(); ++t, ++n) count += stuck(t, t + w) ? 1 : 0;
  return static_cast<double>(count) / static_cast<double>(n);
}

bool has_takeoff(std::span<const State4> path, const PathMetricOptions& options) {
  options.validate();
  return !path.empty() && phase_at(path, path.front()[2], options);
}

bool has_landing(std::span<const State4> path, const PathMetricOptions& options) {
  options.validate();
  return !path.empty() && phase_at(path, path.back()[2], options);
}

bool takeoff_reproduced(std::span<const State4> rollout_states, std::span<const State4> path,
                        const PathMetricOptions& options) {
  require_nonempty("takeoff_reproduced", rollout_states.size(), path.size());
  if (!has_takeoff(path, options)) return false;
  const double z0 = path.front()[2];
  const double target = z0 + options.phase_fraction * (cruise_altitude(path) - z0);
  for (const State4& s : rollout_states) {
    if (s[2] >= target) return true;
  }
  return false;
}

bool landing_reproduced(std::span<const State4> rollout_states, std::span<const State4> path,
                        const PathMetricOptions& options) {
  require_nonempty("landing_reproduced", rollout_states.size(), path.size());
  if (!has_landing(path, options)) return false;
  const double ze = path.back()[2];
  const double rise = cruise_altitude(path) - ze;
  bool airborne = false;
  for (const State4& s : rollout_states)
    airborne = airborne || s[2] >= ze + options.phase_fraction * rise;
  const State4& end = rollout_states.back();
  return airborne && end[2] <= ze + (1.0 - options.phase_fraction) * rise &&
         (end.head<2>() - path.back().head<2>()).norm() <= options.landing_radius_m;
}

RolloutScore score_rollout(const Lattice& lattice, std::span<const State4> rollout_states,
                           const Demonstration& demo, const PathMetricOptions& options) {
  options.validate();
  const std::span<const State4> path(demo.state);
  require_nonempty("score_rollout", rollout_states.size(), path.size());
  RolloutScore r;
  r.to_path = trajectory_deviation(lattice, rollout_states, path);
  r.coverage = trajectory_deviation(lattice, path, rollout_states);
  r.symmetric = 0.5 * (r.to_path + r.coverage);
  r.time_aligned = time_aligned_deviation(lattice, rollout_states, path);
  r.max_accel = max_acceleration(lattice, rollout_states);
  r.progress = path_progress(rollout_states, path, options);
  r.stuck_fraction = stuck_fraction(rollout_states, demo.dt_s, options);
  r.takeoff_applicable = has_takeoff(path, options);
  r.takeoff = takeoff_reproduced(rollout_states, path, options);
  r.landing_applicable = has_landing(path, options);
  r.landing = landing_reproduced(rollout_states, path, options);
  return r;
}

}  // namespace dvpf::core
