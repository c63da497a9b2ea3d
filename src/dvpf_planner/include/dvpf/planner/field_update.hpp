// Safe model updates: the checks a new policy field passes before it may fly, and when a
// checked field replaces the one in use (planner parameters `field_check` and `field_update`).
//
// Checks (check_field; the first that fails names itself in the result):
//   lattice     the field's lattice is valid (the codec) and, when field_check.lattice is set,
//               equal to it
//   limits      for every limit the planner flies with (its configured or the vehicle's
//               advertised limits, 0: none), the field's limit (PolicyField.limits: the limits
//               its speed model was shaped within) is not above it, and, with
//               field_check.require_limits, present (> 0): a field shaped for no limit or a
//               faster vehicle is refused
//   values      every value finite, speed model >= 0 (the codec, before the checks)
//   provenance  with field_check.require_provenance: a non-empty learner version and at least
//               one demonstration (name, steps > 0, digest)
//
// Update policies (field_update):
//   immediate    a checked field replaces the flying one at once (the behaviour before)
//   safe_moment  a checked field is held pending and installed at the first safe moment: no
//                field flies yet, or the vehicle's last status (dvpf/vehicle/status) says it is
//                not flying a field: idle, armed on the ground, in hold or landed (flying,
//                landing and error are not safe). Without any status the only safe moment is
//                "no field yet". A newer pending field supersedes an older one.
//   operator     a checked field is held pending until an operator approves that version on
//                the approval service (topics::kFieldApprovalService, `dvpf_field_approve`);
//                no field yet is not an exception (the operator decides the first one too).
//                A decision on another version than the pending one is refused and answered.
#pragma once

#include <optional>
#include <string>

#include "dvpf/core/lattice.hpp"
#include "dvpf/core/vehicle_limits.hpp"
#include "dvpf/msg/messages.hpp"
#include "dvpf/msg_codec/policy_field_codec.hpp"

namespace dvpf::planner {

enum class FieldUpdate { kImmediate, kSafeMoment, kOperator };
/// "immediate", "safe_moment", "operator"; throws std::invalid_argument otherwise.
FieldUpdate parse_field_update(const std::string& name);
const char* to_string(FieldUpdate u);

struct FieldCheckOptions {
  /// The lattice the planner expects (none: any valid lattice).
  std::optional<core::LatticeSpec> lattice;
  /// A field must carry every limit the planner flies with (not only: not above it).
  bool require_limits = true;
  /// A field must say who learned it from what (learner version, >= 1 demonstration).
  bool require_provenance = true;
};

/// The outcome of check_field: ok, or the check that failed and why.
struct FieldCheck {
  std::string check;  ///< "lattice", "limits", "provenance"; empty when ok
  std::string reason;
  bool ok() const { return check.empty(); }
};

/// The checks of a decoded field against the planner's options and the limits it flies with.
FieldCheck check_field(const msg_codec::DecodedPolicyField& field, const FieldCheckOptions& options,
                       const core::VehicleLimits& flying_limits);

/// True when the vehicle mode (msg::VehicleMode) is a safe moment to swap fields: idle, armed,
/// hold, landed.
bool safe_mode_for_update(std::uint8_t vehicle_mode);

}  // namespace dvpf::planner
