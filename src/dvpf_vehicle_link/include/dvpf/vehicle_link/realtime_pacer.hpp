// Steps a simulation in (scaled) real time against the steady clock: when the vehicle thread
// is to wake next, and how much sim time a wake-up is worth. Pure logic: the steady-clock time
// is an argument (the node reads the clock, the tests give it).
#pragma once

#include <cstdint>

namespace dvpf::vehicle_link {

/// What one wake-up turns into.
struct PacerStep {
  std::int64_t dt_sim_ns = 0;        ///< sim time to advance (0: nothing to do)
  std::int64_t dropped_wall_ns = 0;  ///< wall time not simulated (a stall beyond the cap)
  std::int64_t wall_elapsed_ns = 0;  ///< steady time since the pacer started
};

class RealTimePacer {
 public:
  /// Wakes every `period_ns` of steady time (> 0), from `start_steady_ns`; turns each ns of
  /// steady time into `time_scale` ns of sim time (> 0), at most `max_step_wall_ns` of steady
  /// time per step (the rest of a longer stall is dropped). Throws std::invalid_argument for a
  /// non-positive period, scale or cap.
  RealTimePacer(std::int64_t period_ns, double time_scale, std::int64_t max_step_wall_ns,
                std::int64_t start_steady_ns);

  /// The steady time the thread waits until (it may wake earlier, e.g. for a command).
  std::int64_t next_wake_steady_ns() const { return next_wake_steady_ns_; }

  /// A wake-up at `now_steady_ns` (never before the previous one): the steady time since the
  /// previous wake-up, capped, times the scale (rounded to the ns). A wake-up at or after the
  /// planned one plans the next one a period later; one more than 4 periods late plans it a
  /// period from now (no burst of catch-up steps after a stall). An early wake-up (a command)
  /// keeps the plan.
  PacerStep wake(std::int64_t now_steady_ns);

 private:
  std::int64_t period_ns_;
  double time_scale_;
  std::int64_t max_step_wall_ns_;
  std::int64_t start_steady_ns_;
  std::int64_t next_wake_steady_ns_;
  std::int64_t wall_done_ns_ = 0;  ///< steady time already turned into sim time
};

}  // namespace dvpf::vehicle_link
