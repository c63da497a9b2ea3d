// A demonstration: a time series of observed states and the actions taken.
#pragma once

#include <string>
#include <vector>

#include "dvpf/core/lattice.hpp"

namespace dvpf::core {

/// One demonstration resampled to a fixed step. state[t] is the observation o_t
/// (x_m, y_m, z_m, yaw_rad, yaw unwrapped or wrapped; the core wraps where needed) and
/// action[t] the velocity commanded (or executed) between t and t+1. Invariant:
/// state.size() == action.size() + 1 when non-empty, dt_s > 0.
struct Demonstration {
  std::string name;
  double dt_s = 0.0625;
  std::vector<State4> state;
  std::vector<Velocity4> action;
  /// True when the actions are commanded velocities (x, y and z at least). False when they are
  /// the executed velocity (a CSV without commanded columns): the expected velocity of a
  /// model then points along the executed one by construction, and Table 1's cosine is not
  /// evidence of learning.
  bool commanded = true;

  std::size_t steps() const { return action.size(); }
  /// Executed velocity over step t: (state[t+1] - state[t]) / dt, yaw difference wrapped.
  Velocity4 executed_velocity(std::size_t t) const;
  /// Throws std::invalid_argument naming the demonstration and the problem (sizes, dt,
  /// non-finite values).
  void validate() const;
};

}  // namespace dvpf::core
