// The names and QoS profiles of every DVPF topic, in ONE place that every node includes
// (header-only, part of dvpf_transport: the vocabulary every node shares, next to the neutral
// messages and the QoS profiles).
//
// Conventions: names are "dvpf/<area>/<what>"; publisher and subscriber of a topic use the
// same profile (the command deadline must match on both sides). Stamps (Header::stamp_ns)
// are int64 nanoseconds of the system clock, CLOCK_REALTIME; the vehicle link stamps with
// "simulated wall time" = its start time + simulation time, so in real-time runs stamps are
// comparable with other nodes' clocks on the same host.
#pragma once

#include <chrono>

#include "dvpf/msg/messages.hpp"
#include "dvpf/transport/qos.hpp"

namespace dvpf::topics {

using transport::Qos;

// ---- vehicle link (publisher: dvpf_vehicle_link)
/// msg::PoseStamped, 100 Hz, frame "world". Sensor QoS. Subscribers: belief tracker, tests.
inline constexpr const char* kPose = "dvpf/vehicle/pose";
/// msg::VehicleStatus, 10 Hz and on every failsafe state change. Status QoS.
inline constexpr const char* kVehicleStatus = "dvpf/vehicle/status";
/// msg::PointCloud from the simulated RGB-D camera, 0 (off) to 10 Hz. Sensor QoS (depth 2).
/// Subscriber: perception.
inline constexpr const char* kCameraCloud = "dvpf/camera/cloud";
/// msg::VelocityCommand (world frame), at the control rate. Command QoS. Publisher: planner;
/// subscriber: vehicle link.
inline constexpr const char* kVelocityCommand = "dvpf/vehicle/cmd_vel";

/// Operator commands to the vehicle link (msg::OperatorRequest / msg::OperatorReply on
/// `<this>/request` and `<this>/reply`, transport/service.hpp). Server: vehicle link; clients:
/// `dvpf_operator`, the monitor, tests.
inline constexpr const char* kOperatorService = "dvpf/vehicle/operator";

// ---- every node
/// msg::Heartbeat from every node (Heartbeat::node_name tells them apart), 1 Hz. Status QoS.
inline constexpr const char* kHeartbeat = "dvpf/heartbeat";

// ---- replay / simulation time
/// msg::Clock: the time of a replay (`dvpf_bag play --clock`), 100 Hz by default. Nodes with
/// `use_sim_time: true` (node::NodeClock) read their "now" from it. Clock QoS (best effort,
/// keep last 1, as ROS 2's /clock).
inline constexpr const char* kClock = "dvpf/clock";

// ---- estimator / planner / learner
/// msg::VoxelGrid on the planning lattice. Publisher: perception. Sensor QoS (depth 2).
inline constexpr const char* kVoxelGrid = "dvpf/perception/voxels";
/// msg::SparseBelief after each filter step (one per transition-model dt, 16 Hz by default;
/// not at the pose rate). Publisher: belief tracker. Sensor QoS.
inline constexpr const char* kBelief = "dvpf/belief/sparse";
/// msg::Odometry, the belief's estimate. Publisher: belief tracker. Sensor QoS.
inline constexpr const char* kEstimate = "dvpf/belief/estimate";
/// msg::TransitionModel. Publisher: learner service. Latched-model QoS.
inline constexpr const char* kTransitionModel = "dvpf/model/transition";
/// msg::PolicyField. Publisher: learner service. Latched-model QoS.
inline constexpr const char* kPolicyField = "dvpf/model/policy_field";
/// The planner's field approval service (msg::FieldApproval / msg::FieldApprovalReply on
/// `<this>/request` and `<this>/reply`, transport/service.hpp): with field_update: operator, an
/// operator approves (or discards) the field the planner holds pending. Server: planner;
/// client: `dvpf_field_approve`, tests.
inline constexpr const char* kFieldApprovalService = "dvpf/planner/field_approval";
/// The learner service (request / reply / progress topics: see transport/service.hpp).
inline constexpr const char* kLearnerService = "dvpf/learner";

// ---- QoS profiles
/// Deadline of the command topic (both sides): twice the planner's slowest control period.
inline constexpr std::chrono::milliseconds kCommandDeadline{200};

inline Qos pose_qos() { return Qos::sensor(5); }
inline Qos status_qos() { return Qos::status(10); }
inline Qos heartbeat_qos() { return Qos::status(10); }
inline Qos clock_qos() { return Qos::sensor(1); }
inline Qos cloud_qos() { return Qos::sensor(2); }
inline Qos command_qos() { return Qos::command(kCommandDeadline); }
inline Qos model_qos() { return Qos::latched_model(); }
/// The learner service's progress topic (transport::progress_topic(kLearnerService)).
/// Transient local like the service's request and reply: a job can write its progress before
/// the service's progress writer has matched a client's reader (a 20 ms job on a loaded host
/// did, and the client showed none of it); keep last 64, each client filters its correlation.
inline Qos learner_progress_qos() { return Qos::service_reply(); }

}  // namespace dvpf::topics
