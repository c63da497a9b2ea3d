#include "dvpf/sim/control_noise.hpp"

#include <cmath>
#include <string>

#include "dvpf/sim/error.hpp"
#include "random.hpp"

namespace dvpf::sim {

void ControlNoiseParams::validate() const {
  if (!std::isfinite(std_mps) || std_mps < 0.0) {
    throw SimError("ControlNoiseParams: field 'std_mps' is invalid: " + std::to_string(std_mps));
  }
  if (!std::isfinite(time_constant_s) || time_constant_s <= 0.0) {
    throw SimError("ControlNoiseParams: field 'time_constant_s' is invalid: " +
                   std::to_string(time_constant_s));
  }
  if (!std::isfinite(z_scale) || z_scale < 0.0) {
    throw SimError("ControlNoiseParams: field 'z_scale' is invalid: " + std::to_string(z_scale));
  }
}

ControlNoise::ControlNoise(const ControlNoiseParams& params, std::uint64_t seed)
    : params_(params), rng_(detail::mix_seed(seed, 0x4E4F4953)) {
  params_.validate();
}

const Eigen::Vector3d& ControlNoise::advance(double dt_s) {
  if (params_.std_mps <= 0.0) return value_;
  const double a = std::exp(-dt_s / params_.time_constant_s);
  const double b = params_.std_mps * std::sqrt(1.0 - a * a);
  value_.x() = a * value_.x() + b * detail::gaussian(rng_);
  value_.y() = a * value_.y() + b * detail::gaussian(rng_);
  value_.z() = a * value_.z() + params_.z_scale * b * detail::gaussian(rng_);
  return value_;
}

}  // namespace dvpf::sim
