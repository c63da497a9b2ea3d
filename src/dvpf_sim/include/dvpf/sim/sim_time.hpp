// Simulation time: int64 nanoseconds since the start of a simulation. No wall clock is read
// anywhere in dvpf_sim; time only advances when a caller steps a simulator. The conversions
// and the angle helpers are dvpf_core's (the one home of each), named here for dvpf_sim code.
#pragma once

#include "dvpf/core/angle.hpp"
#include "dvpf/core/duration.hpp"

namespace dvpf::sim {

using core::kNanosPerSecond;
using core::kPi;
using core::to_nanos;    // seconds -> nearest nanosecond; throws std::out_of_range beyond 9.2e9 s
using core::to_seconds;  // nanoseconds -> seconds
using core::wrap_angle;  // onto [-pi, pi)

}  // namespace dvpf::sim
