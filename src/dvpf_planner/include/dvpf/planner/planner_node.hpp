// The planner node: Planner (planner.hpp) behind DDS topics (topics.hpp).
//
// Subscribes topics::kPolicyField (latched model QoS), topics::kVehicleStatus (the vehicle's
// advertised limits, unless limits.from_vehicle is false) and, by `input`, topics::kBelief or
// topics::kPose (sensor QoS); publishes topics::kVelocityCommand (command QoS) for each input,
// at most control_rate_hz. Every command's header.stamp_ns is the stamp of the input it was
// computed from (the belief's stamp is the stamp of the pose it corrected with), so
// pose -> command latency can be measured end to end (dvpf_latency's dvpf_command_latency).
//
// Threading: the decision runs in the input callback (one mutex guards the planner); a policy
// field is decoded outside the mutex and swapped in. Bad messages never throw: invalid
// samples are rejected by the transport (counted), an unusable field is counted and the
// previous one kept.
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "dvpf/io/demo_recorder.hpp"
#include "dvpf/msg/messages.hpp"
#include "dvpf/node/log_throttle.hpp"
#include "dvpf/planner/params.hpp"
#include "dvpf/planner/planner.hpp"
#include "dvpf/transport/participant.hpp"

namespace dvpf::planner {

struct PlannerNodeStats {
  std::uint64_t inputs_received = 0;
  std::uint64_t inputs_rejected = 0;   ///< invalid messages (transport) and bad inputs
  std::uint64_t inputs_throttled = 0;  ///< skipped by control_rate_hz
  std::uint64_t fields_received = 0;
  std::uint64_t fields_rejected = 0;
  std::uint64_t fields_from_cache = 0;     ///< 1 when the field_cache's field was installed
  std::uint64_t field_cache_failures = 0;  ///< cache files that did not load or save
  std::uint64_t commands_published = 0;
  std::uint64_t publish_failures = 0;
  std::uint64_t demo_rows = 0;
  std::uint64_t field_version = 0;
  std::uint64_t limit_updates = 0;  ///< times the vehicle's advertised limits were taken
  core::VehicleLimits limits;       ///< in use
  PlannerCounters planner;
  bool expert_in_laps = false;
  bool expert_done = false;
  std::string last_problem;
};

class PlannerNode {
 public:
  /// The participant must outlive the node. Throws TransportError, std::invalid_argument or
  /// std::runtime_error (demo file not writable).
  PlannerNode(const PlannerParams& params, transport::Participant& participant);
  ~PlannerNode();
  PlannerNode(const PlannerNode&) = delete;
  PlannerNode& operator=(const PlannerNode&) = delete;
  PlannerNodeStats stats() const;

  // Handlers (public for unit tests).
  void on_belief(const msg::SparseBelief& m);
  void on_pose(const msg::PoseStamped& m);
  /// `from_cache`: the field came from params.field_cache (not saved back).
  void on_field(const msg::PolicyField& m, bool from_cache = false);
  void on_status(const msg::VehicleStatus& m);
  void on_rejected(const std::string& topic, const std::string& problem);

 private:
  void publish_command(std::int64_t stamp_ns, const core::Velocity4& v);
  // The bookkeeping of a decision the planner made (rate limit, demonstration row); no command.
  void record_decision(std::int64_t t_ns, const core::State4& observed,
                       const std::optional<core::Velocity4>& command);
  bool throttled(std::int64_t t_ns);

  PlannerParams params_;
  std::int64_t min_period_ns_;
  mutable std::mutex mutex_;
  Planner planner_;
  std::unique_ptr<io::DemoRecorder> recorder_;
  std::optional<std::int64_t> last_command_ns_;
  PlannerNodeStats stats_;
  node::LogThrottle rejected_log_{20, 100};  // rejected messages: 20 in full, then every 100th

  std::unique_ptr<transport::Publisher<msg::VelocityCommand>> command_pub_;
  std::unique_ptr<transport::Subscriber<msg::PolicyField>> field_sub_;
  std::unique_ptr<transport::Subscriber<msg::SparseBelief>> belief_sub_;
  std::unique_ptr<transport::Subscriber<msg::PoseStamped>> pose_sub_;
  std::unique_ptr<transport::Subscriber<msg::VehicleStatus>> status_sub_;
};

}  // namespace dvpf::planner
