#include "dvpf/vehicle_link/geofence.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace dvpf::vehicle_link {
namespace {

constexpr const char* kAxis[3] = {"x", "y", "z"};

[[noreturn]] void fail(const std::string& field, double value, const char* rule) {
  std::ostringstream out;
  out << "geofence." << field << " = " << value << ": must be " << rule;
  throw std::invalid_argument(out.str());
}

}  // namespace

void GeofenceParams::validate() const {
  for (int i = 0; i < 3; ++i) {
    const std::string axis = std::string("[") + kAxis[i] + "]";
    if (!std::isfinite(min_m[static_cast<std::size_t>(i)]))
      fail("min_m" + axis, min_m[static_cast<std::size_t>(i)], "finite");
    if (!std::isfinite(max_m[static_cast<std::size_t>(i)]))
      fail("max_m" + axis, max_m[static_cast<std::size_t>(i)], "finite");
    if (!(min_m[static_cast<std::size_t>(i)] < max_m[static_cast<std::size_t>(i)])) {
      fail("max_m" + axis, max_m[static_cast<std::size_t>(i)], "greater than min_m on that axis");
    }
  }
  if (!(approach_time_s > 0.0) || !std::isfinite(approach_time_s)) {
    fail("approach_time_s", approach_time_s, "finite and > 0");
  }
  if (!(breach_tolerance_m >= 0.0) || !std::isfinite(breach_tolerance_m)) {
    fail("breach_tolerance_m", breach_tolerance_m, "finite and >= 0");
  }
}

std::string GeofenceParams::describe() const {
  std::ostringstream out;
  out << "[" << min_m[0] << ", " << min_m[1] << ", " << min_m[2] << "] .. [" << max_m[0] << ", "
      << max_m[1] << ", " << max_m[2] << "] m, approach " << approach_time_s << " s";
  return out.str();
}

Geofence::Geofence(GeofenceParams params) : params_(params) { params_.validate(); }

bool Geofence::contains(const std::array<double, 3>& p) const {
  for (std::size_t i = 0; i < 3; ++i) {
    if (p[i] < params_.min_m[i] - params_.breach_tolerance_m ||
        p[i] > params_.max_m[i] + params_.breach_tolerance_m) {
      return false;
    }
  }
  return true;
}

Command Geofence::apply(const Command& command, const std::array<double, 3>& p) {
  if (!params_.enabled) return command;
  if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) return command;
  double v[3] = {command.vx_mps, command.vy_mps, command.vz_mps};
  bool changed = false;
  for (std::size_t i = 0; i < 3; ++i) {
    // Towards max: v <= (max - p) / tau; towards min: v >= -(p - min) / tau. Inside the box
    // upper >= 0 >= lower; beyond a face its bound has the inward sign, so the command is
    // forced back in (at most one face per axis can be crossed: min < max).
    const double upper = (params_.max_m[i] - p[i]) / params_.approach_time_s;
    const double lower = -(p[i] - params_.min_m[i]) / params_.approach_time_s;
    double shaped = v[i];
    if (shaped > upper) shaped = upper;
    if (shaped < lower) shaped = lower;
    if (shaped != v[i]) {
      v[i] = shaped;
      changed = true;
    }
  }
  const bool outside = !contains(p);
  if (outside && !outside_) ++breaches_;
  outside_ = outside;
  if (changed) {
    ++limited_steps_;
    if (!limiting_) ++events_;
  }
  limiting_ = changed;
  if (!changed) return command;
  Command out = command;
  out.vx_mps = v[0];
  out.vy_mps = v[1];
  out.vz_mps = v[2];
  return out;
}

}  // namespace dvpf::vehicle_link
