#include "dvpf/vehicle_link/realtime_pacer.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace dvpf::vehicle_link {

RealTimePacer::RealTimePacer(std::int64_t period_ns, double time_scale,
                             std::int64_t max_step_wall_ns, std::int64_t start_steady_ns)
    : period_ns_(period_ns),
      time_scale_(time_scale),
      max_step_wall_ns_(max_step_wall_ns),
      start_steady_ns_(start_steady_ns),
      next_wake_steady_ns_(start_steady_ns + period_ns) {
  if (period_ns <= 0) {
    throw std::invalid_argument("RealTimePacer: period_ns = " + std::to_string(period_ns) +
                                ": must be > 0");
  }
  if (!(time_scale > 0.0) || !std::isfinite(time_scale)) {
    throw std::invalid_argument("RealTimePacer: time_scale = " + std::to_string(time_scale) +
                                ": must be finite and > 0");
  }
  if (max_step_wall_ns <= 0) {
    throw std::invalid_argument(
        "RealTimePacer: max_step_wall_ns = " + std::to_string(max_step_wall_ns) + ": must be > 0");
  }
}

PacerStep RealTimePacer::wake(std::int64_t now_steady_ns) {
  if (now_steady_ns >= next_wake_steady_ns_) {
    next_wake_steady_ns_ += period_ns_;
    if (now_steady_ns - next_wake_steady_ns_ > 4 * period_ns_) {
      next_wake_steady_ns_ = now_steady_ns + period_ns_;
    }
  }
  PacerStep s;
  s.wall_elapsed_ns = now_steady_ns - start_steady_ns_;
  std::int64_t wall_step_ns = s.wall_elapsed_ns - wall_done_ns_;
  if (wall_step_ns > max_step_wall_ns_) {
    s.dropped_wall_ns = wall_step_ns - max_step_wall_ns_;
    wall_step_ns = max_step_wall_ns_;
  }
  wall_done_ns_ = s.wall_elapsed_ns;
  s.dt_sim_ns =
      static_cast<std::int64_t>(std::llround(static_cast<double>(wall_step_ns) * time_scale_));
  return s;
}

}  // namespace dvpf::vehicle_link
