// Wind from N fans placed around the arena, with seeded gusts.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include <Eigen/Core>

namespace dvpf::sim {

/// One fan: a jet leaving a nozzle of radius `nozzle_radius_m` at `p_W_m` along `direction_W`,
/// widening with half-angle `spread_rad`. The axial speed at distance d along the axis is
/// speed_mps * (r0 / r(d))^2 with r(d) = r0 + d tan(spread) (momentum conserving), with a
/// Gaussian radial profile exp(-(radial / r(d))^2); zero behind the fan and beyond range_m.
/// Gusts scale the speed by (1 + g(t)) where g is an Ornstein-Uhlenbeck process with standard
/// deviation gust_std_fraction and correlation time gust_time_constant_s.
struct Fan {
  Eigen::Vector3d p_W_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d direction_W = Eigen::Vector3d::UnitX();
  double speed_mps = 3.0;
  double nozzle_radius_m = 0.25;
  double spread_rad = 0.25;
  double range_m = 8.0;
  double gust_std_fraction = 0.2;
  double gust_time_constant_s = 1.0;

  /// Throws SimError naming the field (prefixed by `who`) when a value is invalid.
  void validate(const char* who) const;
};

/// The wind field of a set of fans. Owns the gust state; advance() moves it in time.
class WindField {
 public:
  WindField(std::vector<Fan> fans, std::uint64_t seed);

  /// Advances the gust processes by dt_s (> 0).
  void advance(double dt_s);
  /// Wind velocity at a point [m/s, world frame] for the current gust state.
  Eigen::Vector3d velocity_W_mps(const Eigen::Vector3d& p_W_m) const;
  /// Wind of one fan without gusts (for tests and visualisation).
  static Eigen::Vector3d steady_velocity_W_mps(const Fan& fan, const Eigen::Vector3d& p_W_m);

  const std::vector<Fan>& fans() const { return fans_; }

 private:
  std::vector<Fan> fans_;
  std::vector<double> gust_;
  std::mt19937_64 rng_;
};

}  // namespace dvpf::sim
