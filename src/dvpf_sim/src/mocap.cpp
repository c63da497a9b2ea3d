#include "dvpf/sim/mocap.hpp"

#include <cmath>
#include <sstream>

#include "dvpf/sim/error.hpp"
#include "dvpf/sim/sim_time.hpp"
#include "random.hpp"

namespace dvpf::sim {

void MocapParams::validate() const {
  auto fail = [](const char* field, double v) {
    std::ostringstream os;
    os << "MocapParams: field '" << field << "' is invalid: " << v;
    throw SimError(os.str());
  };
  if (!std::isfinite(rate_hz) || rate_hz <= 0.0 || rate_hz > 10000.0) fail("rate_hz", rate_hz);
  if (!std::isfinite(position_noise_std_m) || position_noise_std_m < 0.0) {
    fail("position_noise_std_m", position_noise_std_m);
  }
  if (!std::isfinite(yaw_noise_std_rad) || yaw_noise_std_rad < 0.0) {
    fail("yaw_noise_std_rad", yaw_noise_std_rad);
  }
  if (!std::isfinite(dropout_probability) || dropout_probability < 0.0 ||
      dropout_probability >= 1.0) {
    fail("dropout_probability", dropout_probability);
  }
  if (!std::isfinite(dropout_mean_length_samples) || dropout_mean_length_samples < 1.0) {
    fail("dropout_mean_length_samples", dropout_mean_length_samples);
  }
}

MocapSensor::MocapSensor(const MocapParams& params, std::uint64_t seed)
    : params_(params), rng_(detail::mix_seed(seed, 0x4D4F4341)) {
  params_.validate();
  period_ns_ = to_nanos(1.0 / params_.rate_hz);
}

std::optional<MocapSample> MocapSensor::sample(const RigidBodyState& truth) {
  MocapSample s;
  s.t_ns = next_ns_;
  s.sequence = sequence_++;
  next_ns_ += period_ns_;
  // Draw every random number for every slot so a dropout does not shift later noise.
  const Eigen::Vector3d n(detail::gaussian(rng_), detail::gaussian(rng_), detail::gaussian(rng_));
  const double n_yaw = detail::gaussian(rng_);
  const double u_start = detail::uniform01(rng_);
  const double u_len = detail::uniform01(rng_);
  if (dropout_left_ > 0) {
    --dropout_left_;
    return std::nullopt;
  }
  if (u_start < params_.dropout_probability) {
    // Geometric length with the configured mean (>= 1).
    const double p = 1.0 / params_.dropout_mean_length_samples;
    const int len =
        p >= 1.0 ? 1 : 1 + static_cast<int>(std::floor(std::log(1.0 - u_len) / std::log(1.0 - p)));
    dropout_left_ = len - 1;
    return std::nullopt;
  }
  s.p_W_m = truth.p_W_m + params_.position_noise_std_m * n;
  const Eigen::Quaterniond dq(
      Eigen::AngleAxisd(params_.yaw_noise_std_rad * n_yaw, Eigen::Vector3d::UnitZ()));
  const Eigen::Quaterniond q = (dq * truth.q_WB).normalized();
  s.q_WB_wxyz = Eigen::Vector4d(q.w(), q.x(), q.y(), q.z());
  RigidBodyState tmp;
  tmp.q_WB = q;
  s.yaw_rad = tmp.yaw_rad();
  return s;
}

}  // namespace dvpf::sim
