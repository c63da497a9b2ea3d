// Field lists of every message (X-macros), in IDL order. The vendor converters and the test
// sample generators expand these, so a field added to a struct and its IDL only needs to be
// added here too (a field missing in the IDL fails to compile in the backends).
#pragma once

#include <cstddef>
#include <type_traits>

#include "dvpf/msg/messages.hpp"

// Top-level message types (one DDS topic type each).
#define DVPF_MSG_TOPIC_TYPES(X) \
  X(PoseStamped)                \
  X(Odometry)                   \
  X(VelocityCommand)            \
  X(VehicleStatus)              \
  X(Heartbeat)                  \
  X(OperatorRequest)            \
  X(OperatorReply)              \
  X(PointCloud)                 \
  X(VoxelGrid)                  \
  X(SparseBelief)               \
  X(TransitionModel)            \
  X(PolicyField)                \
  X(LearnerRequest)             \
  X(LearnerReply)               \
  X(LearnerProgress)            \
  X(Clock)                      \
  X(FieldApproval)              \
  X(FieldApprovalReply)

// Structs only used as members.
#define DVPF_MSG_NESTED_TYPES(X) \
  X(Header)                      \
  X(LatticeSpec)                 \
  X(Correlation) X(KeyValue) X(Metric) X(DemonstrationRef) X(Provenance) X(VehicleLimits)

#define DVPF_MSG_ALL_TYPES(X) DVPF_MSG_NESTED_TYPES(X) DVPF_MSG_TOPIC_TYPES(X)

#define DVPF_FIELDS_Header(F) F(stamp_ns) F(frame_id)
#define DVPF_FIELDS_LatticeSpec(F) \
  F(x_min_m)                       \
  F(x_max_m) F(x_bins) F(y_min_m) F(y_max_m) F(y_bins) F(z_min_m) F(z_max_m) F(z_bins) F(yaw_bins)
#define DVPF_FIELDS_Correlation(F) F(client_id) F(request_id)
#define DVPF_FIELDS_KeyValue(F) F(key) F(value)
#define DVPF_FIELDS_Metric(F) F(name) F(value)
#define DVPF_FIELDS_DemonstrationRef(F) F(name) F(steps) F(digest)
#define DVPF_FIELDS_Provenance(F) \
  F(learner_version) F(created_ns) F(host) F(job) F(request) F(demonstrations)
#define DVPF_FIELDS_VehicleLimits(F) \
  F(max_speed_xy_mps) F(max_speed_z_mps) F(max_yaw_rate_radps) F(max_accel_mps2)
#define DVPF_FIELDS_PoseStamped(F) \
  F(header) F(x_m) F(y_m) F(z_m) F(roll_rad) F(pitch_rad) F(yaw_rad)
#define DVPF_FIELDS_Odometry(F) \
  F(header)                     \
  F(child_frame_id)             \
  F(x_m)                        \
  F(y_m)                        \
  F(z_m)                        \
  F(roll_rad) F(pitch_rad) F(yaw_rad) F(vx_mps) F(vy_mps) F(vz_mps) F(yaw_rate_radps) F(covariance)
#define DVPF_FIELDS_VelocityCommand(F) F(header) F(vx_mps) F(vy_mps) F(vz_mps) F(yaw_rate_radps)
#define DVPF_FIELDS_VehicleStatus(F)                                             \
  F(header)                                                                      \
  F(mode)                                                                        \
  F(armed)                                                                       \
  F(failsafe_active)                                                             \
  F(battery_fraction)                                                            \
  F(last_command_age_s)                                                          \
  F(rejected_commands)                                                           \
  F(message)                                                                     \
  F(saturated_commands)                                                          \
  F(max_speed_xy_mps) F(max_speed_z_mps) F(max_yaw_rate_radps) F(max_accel_mps2) \
      F(saturation_bound)
#define DVPF_FIELDS_Heartbeat(F) F(header) F(node_name) F(counter) F(health) F(detail)
#define DVPF_FIELDS_OperatorRequest(F) \
  F(correlation) F(header) F(command) F(height_m) F(operator_name)
#define DVPF_FIELDS_OperatorReply(F) F(correlation) F(header) F(accepted) F(message) F(mode)
#define DVPF_FIELDS_PointCloud(F) F(header) F(xyz_m) F(rgb)
#define DVPF_FIELDS_VoxelGrid(F) F(header) F(lattice) F(indices) F(occupancy)
#define DVPF_FIELDS_SparseBelief(F) \
  F(header)                         \
  F(lattice) F(indices) F(probabilities) F(mean_x_m) F(mean_y_m) F(mean_z_m) F(mean_yaw_rad)
#define DVPF_FIELDS_TransitionModel(F) \
  F(header) F(lattice) F(dt_s) F(version) F(kernels) F(provenance)
#define DVPF_FIELDS_PolicyField(F) \
  F(header)                        \
  F(lattice)                       \
  F(version)                       \
  F(values_per_cell)               \
  F(values) F(dt_s) F(temperature) F(speed_prior_weight) F(action_scale) F(limits) F(provenance)
#define DVPF_FIELDS_FieldApproval(F) F(correlation) F(header) F(version) F(approve) F(operator_name)
#define DVPF_FIELDS_FieldApprovalReply(F) \
  F(correlation) F(header) F(accepted) F(message) F(flying_version) F(pending_version)
#define DVPF_FIELDS_LearnerRequest(F) \
  F(correlation) F(header) F(kind) F(demonstration_files) F(output_dir) F(parameters)
#define DVPF_FIELDS_LearnerReply(F) \
  F(correlation) F(header) F(success) F(error_code) F(error_message) F(metrics) F(result_path)
#define DVPF_FIELDS_Clock(F) F(clock_ns)
#define DVPF_FIELDS_LearnerProgress(F) \
  F(correlation) F(header) F(fraction) F(stage) F(iteration) F(loss)

namespace dvpf::msg {

/// The number of top-level message types.
#define DVPF_MSG_COUNT_ONE(T) +1
inline constexpr std::size_t kTopicTypeCount = 0 DVPF_MSG_TOPIC_TYPES(DVPF_MSG_COUNT_ONE);
#undef DVPF_MSG_COUNT_ONE

/// One enumerator per top-level message type.
enum class MsgKind : int {
#define DVPF_MSG_KIND_ENUM(T) k##T,
  DVPF_MSG_TOPIC_TYPES(DVPF_MSG_KIND_ENUM)
#undef DVPF_MSG_KIND_ENUM
};

/// MsgTraits<T>::kind and ::name (the on-wire type name, identical for both vendors).
template <class T>
struct MsgTraits;

#define DVPF_MSG_TRAITS(T)                                \
  template <>                                             \
  struct MsgTraits<T> {                                   \
    static constexpr MsgKind kind = MsgKind::k##T;        \
    static constexpr const char* name = "dvpf_msgs::" #T; \
  };
DVPF_MSG_TOPIC_TYPES(DVPF_MSG_TRAITS)
#undef DVPF_MSG_TRAITS

/// The on-wire type name of a kind, e.g. "dvpf_msgs::PoseStamped".
const char* type_name(MsgKind kind);

/// Calls f(std::type_identity<T>{}) for the message type T of `kind` (f is generic).
template <class F>
decltype(auto) visit_kind(MsgKind kind, F&& f) {
  switch (kind) {
#define DVPF_MSG_VISIT(T) \
  case MsgKind::k##T:     \
    return f(std::type_identity<T>{});
    DVPF_MSG_TOPIC_TYPES(DVPF_MSG_VISIT)
#undef DVPF_MSG_VISIT
  }
  return f(std::type_identity<PoseStamped>{});
}

template <class T>
concept TopicType = requires {
  MsgTraits<T>::kind;
};

}  // namespace dvpf::msg
