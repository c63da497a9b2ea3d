// The belief tracker node: core::BeliefTracker behind DDS topics (topics.hpp).
//
// Subscribes topics::kPose (sensor QoS), topics::kVelocityCommand (command QoS) and
// topics::kTransitionModel (latched); publishes topics::kBelief (msg::SparseBelief) and
// topics::kEstimate (msg::Odometry) once per filter step, stamped with the stamp of the pose
// that step corrected with (so consumers can carry it on: see planner_node.hpp).
//
// Threading: callbacks run on middleware threads; one mutex guards the tracker; the filter
// step (sparse, well under a millisecond) and the publication run in the pose callback.
// Bad messages never throw: the transport rejects invalid samples (counted through
// on_rejected), the tracker rejects non-finite poses / commands and time going backwards,
// and an unusable model is counted and ignored.
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "dvpf/core/belief_tracker.hpp"
#include "dvpf/estimator/params.hpp"
#include "dvpf/msg/messages.hpp"
#include "dvpf/node/log_throttle.hpp"
#include "dvpf/transport/participant.hpp"

namespace dvpf::estimator {

struct BeliefTrackerNodeStats {
  std::uint64_t poses_received = 0;
  std::uint64_t poses_rejected = 0;  ///< by the transport (NaN...) or the tracker
  std::uint64_t commands_received = 0;
  std::uint64_t commands_rejected = 0;
  std::uint64_t models_received = 0;
  std::uint64_t models_rejected = 0;  ///< invalid message or a model the core refuses
  std::uint64_t beliefs_published = 0;
  std::uint64_t publish_failures = 0;
  std::uint64_t filter_steps = 0;
  std::uint64_t reinitialisations = 0;
  std::uint64_t timeline_resets = 0;  ///< the pose stream taken as the timeline after a bad stamp
  std::uint64_t model_version = 0;    ///< of the model in use (0: file / nominal)
  bool has_model = false;
  std::string last_problem;
};

class BeliefTrackerNode {
 public:
  /// `initial_model`: used until a model message arrives (none: no belief until then).
  /// The participant must outlive the node. Throws TransportError or std::invalid_argument.
  BeliefTrackerNode(const BeliefTrackerParams& params,
                    std::optional<core::DynamicsModel> initial_model,
                    transport::Participant& participant);
  ~BeliefTrackerNode();
  BeliefTrackerNode(const BeliefTrackerNode&) = delete;
  BeliefTrackerNode& operator=(const BeliefTrackerNode&) = delete;

  BeliefTrackerNodeStats stats() const;

  // The handlers (public for unit tests that drive the node without a transport).
  void on_pose(const msg::PoseStamped& m);
  void on_command(const msg::VelocityCommand& m);
  void on_model(const msg::TransitionModel& m);
  void on_rejected(const char* topic, const std::string& problem);

 private:
  BeliefTrackerParams params_;
  mutable std::mutex mutex_;
  std::unique_ptr<core::BeliefTracker> tracker_;
  core::Velocity4 last_command_ = core::Velocity4::Zero();
  BeliefTrackerNodeStats stats_;
  node::LogThrottle problem_log_{20, 100};  // problems: 20 in full, then every 100th

  std::unique_ptr<transport::Publisher<msg::SparseBelief>> belief_pub_;
  std::unique_ptr<transport::Publisher<msg::Odometry>> estimate_pub_;
  std::unique_ptr<transport::Subscriber<msg::PoseStamped>> pose_sub_;
  std::unique_ptr<transport::Subscriber<msg::VelocityCommand>> command_sub_;
  std::unique_ptr<transport::Subscriber<msg::TransitionModel>> model_sub_;
};

/// The model the node starts with: the model file, else the nominal model on the configured
/// lattice (none when wait_for_model and no file). Throws io::IoError for a bad file.
std::optional<core::DynamicsModel> initial_model(const BeliefTrackerParams& params);

}  // namespace dvpf::estimator
