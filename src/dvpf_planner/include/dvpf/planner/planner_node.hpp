// The planner node: Planner (planner.hpp) behind DDS topics (topics.hpp).
//
// Subscribes topics::kPolicyField (latched model QoS), topics::kVehicleStatus (the vehicle's
// advertised limits, unless limits.from_vehicle is false) and, by `input`, topics::kBelief or
// topics::kPose (sensor QoS); publishes topics::kVelocityCommand (command QoS) for each input,
// at most control_rate_hz. Every command's header.stamp_ns is the stamp of the input it was
// computed from (the belief's stamp is the stamp of the pose it corrected with), so
// pose -> command latency can be measured end to end (dvpf_latency's dvpf_command_latency).
//
// Safe model updates (field_update.hpp): every field (from DDS or the field cache) passes the
// field checks (params.field_check) before it may fly; a refused one is counted
// (fields_rejected, fields_check_failed) and logged with its version, the check and the
// reason, and the flying field stays. params.field_update decides when a checked field
// replaces the flying one: at once, at the first safe moment (the vehicle's status: subscribed
// to topics::kVehicleStatus also for this), or when an operator approves that version on
// topics::kFieldApprovalService (msg::FieldApproval / msg::FieldApprovalReply, served here;
// client `dvpf_field_approve`). A field from the field cache flew before the restart: it is
// checked but installed without waiting (there is nothing flying to replace).
//
// Threading: the decision runs in the input callback (one mutex guards the planner); a policy
// field is decoded outside the mutex and swapped in. Bad messages never throw: invalid
// samples are rejected by the transport (counted), an unusable field is counted and the
// previous one kept.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "dvpf/io/demo_recorder.hpp"
#include "dvpf/msg/messages.hpp"
#include "dvpf/msg_codec/policy_field_codec.hpp"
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
  std::uint64_t fields_check_failed = 0;   ///< of fields_rejected: refused by a field check
  std::uint64_t fields_pending = 0;        ///< checked fields held pending (field_update)
  std::uint64_t fields_installed = 0;      ///< fields that became the flying one
  std::uint64_t fields_superseded = 0;     ///< pending fields replaced by a newer one
  std::uint64_t fields_discarded = 0;      ///< pending fields an operator discarded
  std::uint64_t approvals_accepted = 0;    ///< approval requests carried out
  std::uint64_t approvals_refused = 0;     ///< approval requests refused (wrong version...)
  std::uint64_t pending_version = 0;       ///< the field held pending (0: none)
  std::string last_field_check;            ///< "<check>: <reason>" of the last refused field
  msg::Provenance field_provenance;        ///< of the flying field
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
  /// An operator's decision on the pending field (also published as the reply when it came
  /// over DDS).
  msg::FieldApprovalReply on_approval(const msg::FieldApproval& m);
  void on_rejected(const std::string& topic, const std::string& problem);

 private:
  void publish_command(std::int64_t stamp_ns, const core::Velocity4& v);
  // The bookkeeping of a decision the planner made (rate limit, demonstration row); no command.
  void record_decision(std::int64_t t_ns, const core::State4& observed,
                       const std::optional<core::Velocity4>& command);
  bool throttled(std::int64_t t_ns);
  struct PendingField {
    msg_codec::DecodedPolicyField decoded;
    msg::PolicyField message;
  };
  // Under mutex_: installs `p` as the flying field; false (counted, logged) when the planner
  // refuses it. The caller saves p.message to the field cache outside the lock.
  bool install_locked(const PendingField& p, bool from_cache);
  /// "policy field version N refused by the field check 'C': reason".
  static std::string check_refusal(std::uint64_t version, const FieldCheck& c);
  /// Counts, keeps and logs a failed check of a field that arrived (the flying one stays).
  void record_check_failure_locked(std::uint64_t version, const FieldCheck& c);
  bool safe_moment_locked() const;
  void save_cache(const msg::PolicyField& m);
  PlannerParams params_;
  std::int64_t min_period_ns_;
  mutable std::mutex mutex_;
  Planner planner_;
  std::unique_ptr<io::DemoRecorder> recorder_;
  std::optional<std::int64_t> last_command_ns_;
  std::optional<PendingField> pending_;
  std::optional<std::uint8_t> last_vehicle_mode_;
  std::map<std::string, std::uint64_t> approval_seen_;  // highest request id per client
  PlannerNodeStats stats_;
  node::LogThrottle rejected_log_{20, 100};  // rejected messages: 20 in full, then every 100th

  std::unique_ptr<transport::Publisher<msg::VelocityCommand>> command_pub_;
  std::unique_ptr<transport::Subscriber<msg::PolicyField>> field_sub_;
  std::unique_ptr<transport::Subscriber<msg::SparseBelief>> belief_sub_;
  std::unique_ptr<transport::Subscriber<msg::PoseStamped>> pose_sub_;
  std::unique_ptr<transport::Subscriber<msg::VehicleStatus>> status_sub_;
  std::unique_ptr<transport::Subscriber<msg::FieldApproval>> approval_sub_;
  std::unique_ptr<transport::Publisher<msg::FieldApprovalReply>> approval_pub_;
};

}  // namespace dvpf::planner
