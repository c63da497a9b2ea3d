#include "dvpf/sim/response_error.hpp"

#include <cmath>
#include <sstream>

#include "dvpf/sim/error.hpp"

namespace dvpf::sim {

bool ResponseErrorParams::is_identity() const {
  return gain_positive == Eigen::Vector3d::Ones() && gain_negative == Eigen::Vector3d::Ones() &&
         push_W_mps == Eigen::Vector3d::Zero() && lag_time_constant_s == 0.0;
}

void ResponseErrorParams::validate() const {
  const auto fail = [](const char* field, int axis, double v, const char* need) {
    std::ostringstream os;
    os << "ResponseErrorParams: " << field;
    if (axis >= 0)
      os << "["
         << "xyz"[axis] << "]";
    os << " must be " << need << ", got " << v;
    throw SimError(os.str());
  };
  for (int a = 0; a < 3; ++a) {
    if (!(gain_positive[a] >= 0.2 && gain_positive[a] <= 2.0)) {
      fail("gain_positive", a, gain_positive[a], "in [0.2, 2]");
    }
    if (!(gain_negative[a] >= 0.2 && gain_negative[a] <= 2.0)) {
      fail("gain_negative", a, gain_negative[a], "in [0.2, 2]");
    }
    if (!(std::abs(push_W_mps[a]) <= 1.0)) fail("push_W_mps", a, push_W_mps[a], "in [-1, 1] m/s");
  }
  if (!(lag_time_constant_s >= 0.0 && lag_time_constant_s <= 5.0)) {
    fail("lag_time_constant_s", -1, lag_time_constant_s, "in [0, 5] s");
  }
}

ResponseError::ResponseError(const ResponseErrorParams& params) : params_(params) {
  params_.validate();
}

Eigen::Vector3d ResponseError::apply(const Eigen::Vector3d& c, double dt_s) {
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) {
    throw SimError("ResponseError::apply: dt_s must be positive and finite, got " +
                   std::to_string(dt_s));
  }
  Eigen::Vector3d v;
  for (int a = 0; a < 3; ++a) {
    v[a] = (c[a] >= 0.0 ? params_.gain_positive[a] : params_.gain_negative[a]) * c[a] +
           params_.push_W_mps[a];
  }
  if (params_.lag_time_constant_s <= 0.0) return v;
  if (!primed_) {
    lagged_ = v;
    primed_ = true;
    return v;
  }
  const double alpha = 1.0 - std::exp(-dt_s / params_.lag_time_constant_s);
  lagged_ += alpha * (v - lagged_);
  return lagged_;
}

void ResponseError::reset() {
  lagged_.setZero();
  primed_ = false;
}

std::vector<std::string> disturbance_condition_names() {
  return {"clean", "push", "gain", "drag_asymmetry", "learnable", "noise", "lag"};
}

std::optional<DisturbanceCondition> disturbance_condition(std::string_view name) {
  DisturbanceCondition c;
  c.name = std::string(name);
  if (name == "clean") {
    c.description = "no disturbance";
  } else if (name == "push") {
    c.description = "steady drift (0.25, -0.15, 0) m/s the velocity loop does not reject";
    c.learnable = true;
    c.response.push_W_mps = {0.25, -0.15, 0.0};
  } else if (name == "gain") {
    c.description = "actuator gain error: x responds with 0.7 of the command, z with 0.8";
    c.learnable = true;
    c.response.gain_positive = c.response.gain_negative = {0.7, 1.0, 0.8};
  } else if (name == "drag_asymmetry") {
    c.description = "direction-dependent drag: -x responds with 0.6, +y with 0.75";
    c.learnable = true;
    c.response.gain_positive = {1.0, 0.75, 1.0};
    c.response.gain_negative = {0.6, 1.0, 1.0};
  } else if (name == "learnable") {
    c.description =
        "all learnable errors at once: g+ (0.75, 0.75, 0.8), g- (0.6, 1.0, 0.8), push (0.2, "
        "-0.1, 0) m/s";
    c.learnable = true;
    c.response.gain_positive = {0.75, 0.75, 0.8};
    c.response.gain_negative = {0.6, 1.0, 0.8};
    c.response.push_W_mps = {0.2, -0.1, 0.0};
  } else if (name == "noise") {
    c.description = "zero-mean control noise: Ornstein-Uhlenbeck 0.3 m/s (z 0.15), 0.5 s";
    c.noise.std_mps = 0.3;
    c.noise.time_constant_s = 0.5;
    c.noise.z_scale = 0.5;
  } else if (name == "lag") {
    c.description = "the command reaches the velocity loop through a 0.4 s first-order lag";
    c.response.lag_time_constant_s = 0.4;
  } else {
    return std::nullopt;
  }
  return c;
}

}  // namespace dvpf::sim
