// Conversions between the neutral DDS messages (dvpf::msg) and the core types (dvpf::core).
// Pure functions: no transport, no clock.
#pragma once

#include <cstdint>
#include <string>

#include "dvpf/core/belief.hpp"
#include "dvpf/core/lattice.hpp"
#include "dvpf/core/transition_model.hpp"
#include "dvpf/core/vehicle_limits.hpp"
#include "dvpf/msg/messages.hpp"
#include "dvpf/msg_codec/error.hpp"

namespace dvpf::msg_codec {

core::LatticeSpec to_core(const msg::LatticeSpec& m);
msg::LatticeSpec to_msg(const core::LatticeSpec& s);

/// Vehicle limits. Throws ConversionError naming the field when one is negative or not finite.
core::VehicleLimits to_core(const msg::VehicleLimits& m);
msg::VehicleLimits to_msg(const core::VehicleLimits& l);

/// The state (x_m, y_m, z_m, yaw_rad) of a pose (roll and pitch dropped).
core::State4 to_state(const msg::PoseStamped& m);
/// The velocity (vx_mps, vy_mps, vz_mps, yaw_rate_radps) of a command.
core::Velocity4 to_velocity(const msg::VelocityCommand& m);

/// A TransitionModel message as a core::DynamicsModel. The message carries no action scale:
/// it is ActionScale::from_lattice(lattice, dt_s), the scale dvpf_learn uses. Throws
/// ConversionError when the lattice, dt_s or a kernel is unusable (a kernel must sum to 1
/// within 1e-6, taps >= 0).
core::DynamicsModel to_dynamics_model(const msg::TransitionModel& m);
/// The message of a model (kernels as probabilities) with its provenance.
msg::TransitionModel to_msg(const core::DynamicsModel& model, std::uint64_t version,
                            const msg::Provenance& provenance = {});

/// A belief message as a core belief on `lattice`. Throws ConversionError when the message's
/// lattice differs from `lattice`, the sizes differ, an index is out of range or repeated, or
/// the masses are not a distribution (negative, non-finite, sum off 1 by more than 1e-6 before
/// renormalisation). The result is sorted and renormalised.
core::SparseBelief to_core_belief(const msg::SparseBelief& m, const core::Lattice& lattice);
/// The message of a belief with its mean state.
msg::SparseBelief to_msg(const core::SparseBelief& belief, const core::Lattice& lattice,
                         const core::State4& mean, const msg::Header& header);

/// The belief's estimate as odometry: position and yaw of the mean, velocity from `velocity`
/// (e.g. the commanded velocity), covariance the belief's second moment over (x, y, z, yaw)
/// about the mean (yaw differences wrapped).
msg::Odometry estimate_odometry(const core::SparseBelief& belief, const core::Lattice& lattice,
                                const core::State4& mean, const core::Velocity4& velocity,
                                const msg::Header& header, const std::string& child_frame_id);

}  // namespace dvpf::msg_codec
