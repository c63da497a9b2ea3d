#include "dvpf/core/vehicle_limits.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace dvpf::core {
namespace {

constexpr double kTolerance = 1e-9;

bool over(double value, double limit) { return limit > 0.0 && value > limit * (1.0 + kTolerance); }

void require(double v, const char* field) {
  if (!std::isfinite(v) || v < 0.0) {
    throw std::invalid_argument(std::string("VehicleLimits.") + field + " = " + std::to_string(v) +
                                ": must be finite and >= 0 (0: no limit)");
  }
}

}  // namespace

bool VehicleLimits::any() const {
  return max_speed_xy_mps > 0.0 || max_speed_z_mps > 0.0 || max_yaw_rate_radps > 0.0 ||
         max_accel_mps2 > 0.0;
}

void VehicleLimits::validate() const {
  require(max_speed_xy_mps, "max_speed_xy_mps");
  require(max_speed_z_mps, "max_speed_z_mps");
  require(max_yaw_rate_radps, "max_yaw_rate_radps");
  require(max_accel_mps2, "max_accel_mps2");
}

ShapedCommand shape_to_limits(const Velocity4& v, const VehicleLimits& l) {
  ShapedCommand out;
  out.velocity = v;
  if (!v.allFinite()) return out;
  const double xy = std::hypot(v[0], v[1]);
  const double z = std::abs(v[2]);
  double k = 1.0;
  if (over(xy, l.max_speed_xy_mps)) k = std::min(k, l.max_speed_xy_mps / xy);
  if (over(z, l.max_speed_z_mps)) k = std::min(k, l.max_speed_z_mps / z);
  if (k < 1.0) {
    out.velocity.head<3>() *= k;
    out.translation_scaled = true;
  }
  if (over(std::abs(v[3]), l.max_yaw_rate_radps)) {
    out.velocity[3] = std::copysign(l.max_yaw_rate_radps, v[3]);
    out.yaw_clamped = true;
  }
  return out;
}

ShapedCommand shape_to_limits(const Velocity4& v, const VehicleLimits& l, const Velocity4& previous,
                              double dt_s) {
  ShapedCommand out = shape_to_limits(v, l);
  if (!(l.max_accel_mps2 > 0.0) || !(dt_s > 0.0) || !std::isfinite(dt_s) ||
      !out.velocity.allFinite() || !previous.allFinite()) {
    return out;
  }
  const Eigen::Vector3d change = out.velocity.head<3>() - previous.head<3>();
  const double max_change = l.max_accel_mps2 * dt_s;
  const double n = change.norm();
  if (n > max_change * (1.0 + kTolerance)) {
    out.velocity.head<3>() = previous.head<3>() + change * (max_change / n);
    out.accel_limited = true;
  }
  return out;
}

bool exceeds_limits(const Velocity4& v, const VehicleLimits& l) {
  return over(std::hypot(v[0], v[1]), l.max_speed_xy_mps) ||
         over(std::abs(v[2]), l.max_speed_z_mps) || over(std::abs(v[3]), l.max_yaw_rate_radps);
}

}  // namespace dvpf::core
