// The health the vehicle link reports in each heartbeat (ok / warn / error). Pure logic: the
// counters are given at each beat and compared with those of the previous beat.
#pragma once

#include <cstdint>

#include "dvpf/msg/messages.hpp"

namespace dvpf::vehicle_link {

/// What the health of one beat depends on (counters: totals since the start).
struct HealthInputs {
  bool collided = false;
  bool emergency_stop = false;  ///< the operator gate is in emergency stop
  bool failsafe_active = false;
  std::uint64_t backend_errors = 0;
  std::uint64_t rejected_commands = 0;  ///< by the watchdog
  std::uint64_t lagging_steps = 0;      ///< steps where the vehicle thread fell behind
};

class HeartbeatHealth {
 public:
  /// The health of a beat: kError for a collision, an emergency stop or a backend error since
  /// the previous beat; else kWarn for an active failsafe, a rejected command or a lagging
  /// step since the previous beat; else kOk. Remembers the counters for the next beat (the
  /// first beat compares with zero).
  msg::Health beat(const HealthInputs& in);

 private:
  std::uint64_t backend_errors_ = 0;
  std::uint64_t rejected_commands_ = 0;
  std::uint64_t lagging_steps_ = 0;
};

}  // namespace dvpf::vehicle_link
