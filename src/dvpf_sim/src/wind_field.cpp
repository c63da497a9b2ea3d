#include "dvpf/sim/wind_field.hpp"

#include <cmath>
#include <sstream>
#include <string>

#include "dvpf/sim/error.hpp"
#include "random.hpp"

namespace dvpf::sim {
namespace {

void check(bool ok, const char* who, const char* field, double value) {
  if (!ok) {
    std::ostringstream os;
    os << who << ": field '" << field << "' is invalid: " << value;
    throw SimError(os.str());
  }
}

}  // namespace

void Fan::validate(const char* who) const {
  for (int i = 0; i < 3; ++i) check(std::isfinite(p_W_m(i)), who, "position_m", p_W_m(i));
  check(direction_W.allFinite() && direction_W.norm() > 1e-9, who, "direction", direction_W.norm());
  check(std::isfinite(speed_mps) && speed_mps >= 0.0, who, "speed_mps", speed_mps);
  check(std::isfinite(nozzle_radius_m) && nozzle_radius_m > 0.0, who, "nozzle_radius_m",
        nozzle_radius_m);
  check(std::isfinite(spread_rad) && spread_rad >= 0.0 && spread_rad < 1.5, who, "spread_rad",
        spread_rad);
  check(std::isfinite(range_m) && range_m > 0.0, who, "range_m", range_m);
  check(std::isfinite(gust_std_fraction) && gust_std_fraction >= 0.0, who, "gust_std_fraction",
        gust_std_fraction);
  check(std::isfinite(gust_time_constant_s) && gust_time_constant_s > 0.0, who,
        "gust_time_constant_s", gust_time_constant_s);
}

WindField::WindField(std::vector<Fan> fans, std::uint64_t seed)
    : fans_(std::move(fans)), gust_(fans_.size(), 0.0), rng_(detail::mix_seed(seed, 0x57494E44)) {
  for (std::size_t i = 0; i < fans_.size(); ++i) {
    const std::string who = "fans[" + std::to_string(i) + "]";
    fans_[i].validate(who.c_str());
    fans_[i].direction_W.normalize();
  }
}

void WindField::advance(double dt_s) {
  if (!std::isfinite(dt_s) || dt_s <= 0.0) {
    throw SimError("WindField::advance: dt_s must be positive, got " + std::to_string(dt_s));
  }
  for (std::size_t i = 0; i < fans_.size(); ++i) {
    const double a = std::exp(-dt_s / fans_[i].gust_time_constant_s);
    gust_[i] =
        a * gust_[i] + fans_[i].gust_std_fraction * std::sqrt(1.0 - a * a) * detail::gaussian(rng_);
  }
}

Eigen::Vector3d WindField::steady_velocity_W_mps(const Fan& fan, const Eigen::Vector3d& p_W_m) {
  const Eigen::Vector3d dir = fan.direction_W.normalized();
  const Eigen::Vector3d d = p_W_m - fan.p_W_m;
  const double along = d.dot(dir);
  if (along <= 0.0 || along > fan.range_m) return Eigen::Vector3d::Zero();
  const double radial = (d - along * dir).norm();
  const double r = fan.nozzle_radius_m + along * std::tan(fan.spread_rad);
  const double ratio = fan.nozzle_radius_m / r;
  const double speed = fan.speed_mps * ratio * ratio * std::exp(-(radial * radial) / (r * r));
  return speed * dir;
}

Eigen::Vector3d WindField::velocity_W_mps(const Eigen::Vector3d& p_W_m) const {
  Eigen::Vector3d wind = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < fans_.size(); ++i) {
    wind += std::max(0.0, 1.0 + gust_[i]) * steady_velocity_W_mps(fans_[i], p_W_m);
  }
  return wind;
}

}  // namespace dvpf::sim
