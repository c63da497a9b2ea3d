// Small lattices and synthetic demonstrations for tests. Names dvpf_core types: the consumer
// links dvpf_core (dvpf_testing itself sits below every DVPF package, see its CMakeLists.txt).
#pragma once

#include <cmath>
#include <cstddef>
#include <string>

#include "dvpf/core/angle.hpp"
#include "dvpf/core/demonstration.hpp"
#include "dvpf/core/lattice.hpp"

namespace dvpf::testing {

/// A lattice spec with `nx` x `ny` x `nz` points over [x0, x1] x [y0, y1] x [z0, z1] and
/// `yaw_bins` yaw bins.
inline core::LatticeSpec lattice_spec(double x0, double x1, int nx, double y0, double y1, int ny,
                                      double z0, double z1, int nz, int yaw_bins) {
  core::LatticeSpec s;
  s.x = {x0, x1, nx};
  s.y = {y0, y1, ny};
  s.z = {z0, z1, nz};
  s.yaw_bins = yaw_bins;
  return s;
}

/// 9 x 9 x 5 x 4 over [-2, 2]^2 x [0, 2] (0.5 m cells): small enough for any node test.
inline core::LatticeSpec small_lattice_spec() {
  return lattice_spec(-2.0, 2.0, 9, -2.0, 2.0, 9, 0.0, 2.0, 5, 4);
}

/// A horizontal circle like the shared real flights, flown at constant speed with the yaw
/// tangent to it; the actions are the executed velocities (`commanded` keeps its default).
struct CircleDemo {
  double radius_m = 1.75;
  double speed_mps = 1.4;
  double z_m = 0.75;
  double dt_s = 1.0 / 16.0;
  double phase0_rad = 0.0;
  double laps = 1.0;
};

/// Samples k = 0 .. floor(laps * 2 pi / omega / dt) of `c` (omega = speed / radius).
inline core::Demonstration circle_demonstration(const CircleDemo& c) {
  core::Demonstration d;
  d.name = "circle";
  d.dt_s = c.dt_s;
  const double omega = c.speed_mps / c.radius_m;
  const auto steps = static_cast<std::size_t>(c.laps * core::kTwoPi / omega / c.dt_s);
  for (std::size_t t = 0; t <= steps; ++t) {
    const double phase = c.phase0_rad + omega * c.dt_s * static_cast<double>(t);
    d.state.emplace_back(c.radius_m * std::cos(phase), c.radius_m * std::sin(phase), c.z_m,
                         core::wrap_angle(phase + core::kPi / 2.0));
  }
  for (std::size_t t = 0; t < steps; ++t) d.action.push_back(d.executed_velocity(t));
  return d;
}

}  // namespace dvpf::testing
