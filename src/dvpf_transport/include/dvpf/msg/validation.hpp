// Semantic checks of received messages: finite numbers, consistent sequence lengths, indices
// inside the lattice. Subscribers run these by default and count (never deliver) failures;
// nodes can also call them directly.
#pragma once

#include <cstdint>
#include <string>

#include "dvpf/msg/messages.hpp"

namespace dvpf::msg {

/// The outcome of a check: ok, or the first problem found, naming the field and the value
/// (e.g. "PoseStamped.x_m is not finite (nan)").
struct Validation {
  bool ok = true;
  std::string problem;
  explicit operator bool() const { return ok; }
  static Validation Ok() { return {}; }
  static Validation Fail(std::string what) { return {false, std::move(what)}; }
};

/// Tolerance on the total mass of a SparseBelief (|sum - 1| <= this).
inline constexpr double kBeliefMassTolerance = 1e-3;

/// Number of 4D cells of a lattice (0 when a bin count is not positive).
std::uint64_t cell_count(const LatticeSpec& spec);
/// Number of 3D (x, y, z) cells of a lattice (0 when a bin count is not positive).
std::uint64_t cell_count_xyz(const LatticeSpec& spec);

// Checks per type. Rules beyond "every floating-point field is finite":
// - LatticeSpec: max > min, bins >= 2 on x, y, z, yaw_bins >= 3, at most 2^32 cells.
// - VehicleStatus: mode <= kVehicleModeMax, battery_fraction in [0, 1], limits >= 0 (0: none).
//   Heartbeat: health known.
// - PointCloud: xyz_m.size() % 3 == 0; rgb empty or the same size as xyz_m.
// - VoxelGrid: indices.size() == occupancy.size(), indices < 3D cells, occupancy in [0, 1].
// - SparseBelief: indices.size() == probabilities.size(), indices < cells, masses >= 0 and
//   summing to 1 within kBeliefMassTolerance (when not empty).
// - TransitionModel: dt_s > 0, kernel taps >= 0.
// - PolicyField: values_per_cell >= 1, values.size() == cells * values_per_cell; dt_s,
//   temperature, speed_prior_weight, action_scale and limits finite and >= 0 (0: not given).
//   The provenance is not checked here (an old sender's empty one is valid on the wire): the
//   planner's field checks refuse a field without one.
// - FieldApproval, FieldApprovalReply: correlation.client_id not empty.
// - Learner messages: correlation.client_id not empty; progress fraction in [0, 1].
//   An unknown LearnerRequest::kind is valid here: the server must answer it with an error.
Validation validate(const LatticeSpec& m);
Validation validate(const PoseStamped& m);
Validation validate(const Odometry& m);
Validation validate(const VelocityCommand& m);
Validation validate(const VehicleStatus& m);
Validation validate(const Heartbeat& m);
Validation validate(const PointCloud& m);
Validation validate(const VoxelGrid& m);
Validation validate(const SparseBelief& m);
Validation validate(const TransitionModel& m);
Validation validate(const PolicyField& m);
Validation validate(const LearnerRequest& m);
Validation validate(const LearnerReply& m);
Validation validate(const LearnerProgress& m);
Validation validate(const Clock& m);
Validation validate(const OperatorRequest& m);
Validation validate(const OperatorReply& m);
Validation validate(const FieldApproval& m);
Validation validate(const FieldApprovalReply& m);

}  // namespace dvpf::msg
