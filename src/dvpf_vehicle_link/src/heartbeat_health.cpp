#include "dvpf/vehicle_link/heartbeat_health.hpp"

namespace dvpf::vehicle_link {

msg::Health HeartbeatHealth::beat(const HealthInputs& in) {
  msg::Health h = msg::Health::kOk;
  if (in.collided || in.emergency_stop || in.backend_errors != backend_errors_) {
    h = msg::Health::kError;
  } else if (in.failsafe_active || in.rejected_commands != rejected_commands_ ||
             in.lagging_steps != lagging_steps_) {
    h = msg::Health::kWarn;
  }
  backend_errors_ = in.backend_errors;
  rejected_commands_ = in.rejected_commands;
  lagging_steps_ = in.lagging_steps;
  return h;
}

}  // namespace dvpf::vehicle_link
