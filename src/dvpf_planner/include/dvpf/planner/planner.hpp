// The planner's decision logic, free of DDS and clocks (time is an argument):
//
//   dvpf    : the learned vector policy field; QMDP over the sparse belief, softmax with a
//             temperature, speed from the field's speed model (core::VectorPolicyField, kDvpf)
//   vanilla : the QMDP-RCNN baseline; discrete argmax action, unit basis velocity at the
//             nominal speed (core::VectorPolicyField, kVanilla, from the belief's mean state)
//   expert  : the circle expert (circle_expert.hpp), to collect demonstrations
//
// Inputs are a belief (with its mean) or a pose; each decide_* call returns the command for
// that input, or nothing (no field yet, bad input, not of the stream it follows), with the
// reason counted. Inputs pass an input gate first (input_gate.hpp; one for beliefs, one for
// poses): a sample of another lattice or stamped far from the stream's latest stamp is refused
// unless a run of such samples confirms a new stream.
//
// Every command (all modes) is shaped to the vehicle's limits (core::shape_to_limits:
// translation scaled to the tighter of the horizontal and vertical limits, direction kept; yaw
// rate clamped on its own; the change of translation limited by the acceleration limit if
// any), and each shaping is counted. The limits come from the options until the vehicle
// advertises its own (set_vehicle_limits, from dvpf/vehicle/status in the node).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>

#include "dvpf/core/belief.hpp"
#include "dvpf/core/lattice.hpp"
#include "dvpf/core/qmdp_policy.hpp"
#include "dvpf/core/vehicle_limits.hpp"
#include "dvpf/msg_codec/policy_field_codec.hpp"
#include "dvpf/planner/circle_expert.hpp"
#include "dvpf/planner/input_gate.hpp"

namespace dvpf::planner {

enum class PlannerMode { kDvpf, kVanilla, kExpert };

/// The largest policy field the planner installs: 2^22 lattice cells (about 4.2 million; ten
/// times the default 34 x 34 x 21 x 16 lattice; Q alone 256 MiB). A larger field is refused
/// (counted) and the previous one kept.
inline constexpr std::uint64_t kMaxFieldCells = std::uint64_t{1} << 22;
/// "dvpf", "vanilla", "expert"; throws std::invalid_argument otherwise.
PlannerMode parse_mode(const std::string& name);
const char* to_string(PlannerMode mode);

struct PlannerOptions {
  PlannerMode mode = PlannerMode::kDvpf;
  /// Softmax temperature of the DVPF action memberships (> 0). temperature, dt_s and
  /// speed_prior_weight apply only to fields that do not carry their own (the learner
  /// service's fields carry them, and the action scale: see msg_codec::FieldParameters).
  double temperature = 1.0;
  double min_direction_l1 = 1e-3;
  /// Vanilla: scaled L1 speed (1 = one lattice cell per filter step); <= 0: the speed model's
  /// global mean.
  double vanilla_scaled_speed = 1.0;
  /// The filter step the field was learned with: ActionScale::from_lattice(lattice, dt_s).
  double dt_s = 0.0625;
  /// Prior weight of the speed model (as the learner's).
  double speed_prior_weight = 1.0;
  /// Scaled speed when the field carries no speed model (values_per_cell = 8).
  double fallback_scaled_speed = 1.0;
  CircleExpertOptions expert;
  /// The vehicle's limits until it advertises its own (0: none).
  core::VehicleLimits limits;
  /// Which input stream is followed (lattice, stamps).
  InputGateOptions input_gate;
  /// Throws std::invalid_argument naming the field.
  void validate() const;
};

struct PlannerCounters {
  std::uint64_t decisions = 0;          ///< commands returned
  std::uint64_t waiting_for_field = 0;  ///< dvpf / vanilla input before a field
  std::uint64_t bad_inputs = 0;         ///< non-finite state, inconsistent belief
  std::uint64_t inputs_gated = 0;       ///< not of the followed stream (input_gate.hpp)
  std::uint64_t input_switches = 0;     ///< times a confirmed new stream was taken
  std::uint64_t belief_fallbacks = 0;   ///< belief unusable (other lattice...): mean state used
  std::uint64_t fields_accepted = 0;
  std::uint64_t fields_rejected = 0;
  std::uint64_t commands_shaped = 0;     ///< commands changed by the limits (any rule)
  std::uint64_t translation_scaled = 0;  ///< of those: translation scaled (speed limits)
  std::uint64_t yaw_clamped = 0;         ///< of those: yaw rate clamped
  std::uint64_t accel_limited = 0;       ///< of those: change limited by the acceleration limit
};

class Planner {
 public:
  /// Throws std::invalid_argument on bad options.
  explicit Planner(const PlannerOptions& options);
  ~Planner();
  Planner(Planner&&) noexcept;
  Planner& operator=(Planner&&) noexcept;

  const PlannerOptions& options() const { return options_; }
  PlannerMode mode() const { return options_.mode; }

  /// Installs a policy field (dvpf / vanilla). Throws std::invalid_argument (the field is
  /// counted as rejected and the previous one kept).
  void set_policy_field(const msg_codec::DecodedPolicyField& field);
  bool has_policy_field() const { return field_ != nullptr; }
  std::uint64_t field_version() const { return field_version_; }

  /// The command for a belief message stamped t_ns. dvpf: QMDP over `belief` (its lattice must
  /// be the field's; otherwise the mean state is used and counted); vanilla: from the mean;
  /// expert: tracks the circle from the mean.
  std::optional<core::Velocity4> decide_belief(std::int64_t t_ns, const msg::SparseBelief& belief);
  /// The command for an observed state at t_ns (a pose).
  std::optional<core::Velocity4> decide_state(std::int64_t t_ns, const core::State4& observed);

  /// The limits commands are shaped to from now on (validated: throws std::invalid_argument).
  void set_vehicle_limits(const core::VehicleLimits& limits);
  const core::VehicleLimits& vehicle_limits() const { return limits_; }

  /// Expert only: the expert's latest output (reference, in_laps, done); nullopt before start.
  const std::optional<ExpertCommand>& last_expert_command() const { return last_expert_; }
  /// Expert only: the time of the expert's first input (flight start), if started.
  std::optional<std::int64_t> expert_start_ns() const { return expert_t0_ns_; }
  const PlannerCounters& counters() const { return counters_; }

 private:
  bool admit(std::int64_t t_ns, const std::optional<msg::LatticeSpec>& lattice);
  std::optional<core::Velocity4> expert(std::int64_t t_ns, const core::State4& observed);
  std::optional<core::Velocity4> decide_raw(std::int64_t t_ns, const core::State4& observed);
  std::optional<core::Velocity4> shape(std::int64_t t_ns, std::optional<core::Velocity4> v);

  PlannerOptions options_;
  std::unique_ptr<core::VectorPolicyField> field_;
  std::unique_ptr<core::Lattice> field_lattice_;
  std::uint64_t field_version_ = 0;
  std::unique_ptr<CircleExpert> expert_;
  std::optional<std::int64_t> expert_t0_ns_;
  std::optional<ExpertCommand> last_expert_;
  PlannerCounters counters_;
  InputGate belief_gate_;
  InputGate pose_gate_;
  core::VehicleLimits limits_;
  std::optional<std::pair<std::int64_t, core::Velocity4>> last_command_;
};

}  // namespace dvpf::planner
