// The learner service node (dvpf_learner_service): the jobs of dvpf_learn behind the DDS
// request / reply service topics::kLearnerService (transport/service.hpp).
//
// ## Requests (msg::LearnerRequest)
// `kind` (msg::LearnerRequestKind), `demonstration_files` (CSV, see demonstration_csv.hpp),
// `output_dir` (empty: the node's output_dir parameter; created when missing) and
// `parameters` (key / value strings; an unknown key is an error):
//
//   | kind              | does                                  | parameters (all optional)    |
//   |-------------------|---------------------------------------|------------------------------|
//   | 1 learn transition| learn_transitions (Table 1), writes   | config (DvpfConfig YAML),     |
//   |                   | transition.dvpf + transition.json,    | epochs, seed, dt_s            |
//   |                   | publishes the TransitionModel         |                              |
//   | 2 learn reward    | learn_rewards (DVPF + vanilla), writes| transition (model file;       |
//   |                   | policy.dvpf + reward.json, publishes  | default: this node's last     |
//   |                   | the PolicyField                       | model), epochs, seed,        |
//   |                   |                                       | temperature, gamma,          |
//   |                   |                                       | learning_rate, field,        |
//   |                   |                                       | max_speed_xy_mps,            |
//   |                   |                                       | max_speed_z_mps,             |
//   |                   |                                       | max_yaw_rate_radps,          |
//   |                   |                                       | max_accel_mps2 (vehicle      |
//   |                   |                                       | limits; see the parameters)  |
//   | 3 plan / evaluate | publishes the PolicyField of a policy;| policy (DVPF-POLICY file;     |
//   |                   | with demonstration files also Table 2 | default: this node's last     |
//   |                   | (evaluate_table2), writes table2.json | policy), field, seeds, seed   |
//
// `field` = dvpf (default: the node's publish_field parameter) or vanilla: which policy's Q
// goes into the published PolicyField. Files of kind 1 and 2 need demonstration files.
//
// ## Replies (msg::LearnerReply)
// success, metrics (name / value) and result_path (the model, the policy, or table2.json; the
// policy file for a plan without demonstrations). Metrics: kind 1 `table1_all`,
// `table1_<action>` (actions with samples), `training_samples`, `final_loss`, `seconds`;
// kind 2 `dvpf_final_loss`, `vanilla_final_loss`, `samples`, `seconds`, and the vehicle limits
// the speed model was fitted within: `limit_xy_mps`, `limit_z_mps`, `limit_yaw_rate_radps`,
// `limits_from_vehicle` (1: advertised by the vehicle), `demo_steps_over_limits`,
// `demo_fraction_over_limits`, `demo_max_xy_mps`, `demo_max_yaw_rate_radps`; kind 3
// `field_version` and, with demonstrations, `dvpf_deviation`, `dvpf_max_accel`,
// `vanilla_deviation`, `vanilla_max_accel`, `rollouts`, `seconds`.
// Failures: success = false, error_code kBadRequest (unknown kind, unknown or malformed
// parameter, missing files), kJobFailed (unreadable or mismatched input, e.g. a lattice
// mismatch or a corrupt file: the IoError / std::invalid_argument text), kInterrupted
// (SIGINT / SIGTERM during the job); error_message says why. Nothing a request holds crashes
// the node.
//
// ## Topics
// - `dvpf/learner/request`, `/reply` (service QoS), `/progress` (msg::LearnerProgress,
//   status QoS depth 64, after each epoch: stage "transition", "reward dvpf",
//   "reward vanilla", "evaluate"; fraction of the whole request, iteration = epoch, loss).
// - topics::kTransitionModel (msg::TransitionModel, latched model QoS): kernels as
//   probabilities, version = 1, 2, ... per model published, with its provenance.
// - topics::kPolicyField (msg::PolicyField, latched model QoS), the layout of dvpf_msg_codec
//   (msg_codec/policy_field_codec.hpp, version 1), encoded with msg_codec::encode_policy_field:
//     values[cell * 10 + k], cell = flat 4D lattice index (core::Lattice, x innermost);
//     k = 0..7 Q(cell, a_k) for +x -x +y -y +z -z +yaw -yaw (the chosen policy's Q),
//     k = 8 speed-model weight[cell], k = 9 speed-model weighted_speed[cell];
//     values_per_cell = 10, version = 1, 2, ... per field published.
//   The message also carries the policy's dt_s, temperature, speed prior weight and action
//   scale, the vehicle limits its speed model was shaped within (PolicyOptions::limits) and
//   its provenance. The node logs them when it publishes.
// - Provenance (msg::Provenance on both): learner_version = DVPF_LEARNER_VERSION (package
//   version + "+<git commit>" at configure time), created_ns (the wall clock given), host,
//   job ("learn transition", "learn reward"), request = the request's correlation, and per
//   demonstration file: base name, steps loaded, digest "fnv1a64:<hex>" of the CSV file's
//   bytes (of a bag folder: of the steps read). Written beside every model / policy file as
//   NAME.provenance (msg_codec/provenance.hpp text form), persisted with them, republished
//   after a restart; a plan of a policy file publishes the file's .provenance (none: an empty
//   provenance, logged: planners that require one refuse that field).
// - topics::kHeartbeat (msg::Heartbeat, node_name, health kOk idle / busy, detail).
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>

#include "dvpf/core/transition_model.hpp"
#include "dvpf/io/config.hpp"
#include "dvpf/io/policy_file.hpp"
#include "dvpf/learner/evaluate_job.hpp"
#include "dvpf/learner/reward_job.hpp"
#include "dvpf/msg/messages.hpp"
#include "dvpf/node/node_support.hpp"
#include "dvpf/transport/participant.hpp"
#include "dvpf/transport/service.hpp"

namespace dvpf::learner {

/// LearnerReply::error_code values.
inline constexpr std::int32_t kBadRequest = 1;
inline constexpr std::int32_t kJobFailed = 2;
inline constexpr std::int32_t kInterrupted = 3;

/// Parameters of dvpf_learner_service (config/learner_service.yaml):
///
///   node_name: dvpf_learner_service
///   heartbeat_hz: 1.0
///   dds: {vendor: cyclonedds, domain_id: 0}
///   config: ""                 # DvpfConfig YAML for learn transition (relative to this file)
///   output_dir: learner_out    # when a request names none (relative to the working folder)
///   publish_field: dvpf        # dvpf | vanilla
///   persist_dir: ""            # "" = off; else the last model and field survive a restart
///                              # (relative to this file; see LearnerService)
///   reward: {epochs: 20, seed: 1, temperature: 1.0, gamma: 0.9, learning_rate: 0.05}
///   evaluate: {seeds: 5, seed: 1, start_noise_m: 0.05}
///   vehicle_limits: {max_speed_xy_mps: 0.0, max_speed_z_mps: 0.0, max_yaw_rate_radps: 0.0,
///                    max_accel_mps2: 0.0, from_vehicle: true}
///     # the reward job's speed model is fitted within these (0: none); from_vehicle: the
///     # limits the vehicle advertises in dvpf/vehicle/status win when one is on the bus; a
///     # learn-reward request's parameters max_speed_xy_mps, max_speed_z_mps,
///     # max_yaw_rate_radps, max_accel_mps2 win over both
struct LearnerServiceParams {
  node::CommonParams common = node::CommonParams::named("dvpf_learner_service");
  std::filesystem::path config_file;  ///< empty: built-in DvpfConfig defaults
  io::DvpfConfig config;              ///< loaded from config_file
  std::filesystem::path output_dir = "learner_out";
  core::PolicyKind publish_field = core::PolicyKind::kDvpf;
  /// Empty: nothing persisted. Otherwise the last transition model and the last published
  /// policy (and which field of it) are kept there and republished when the service starts.
  std::filesystem::path persist_dir;
  RewardJobOptions reward;
  EvaluateJobOptions evaluate;
  /// Take the vehicle limits from dvpf/vehicle/status when a vehicle is on the bus.
  bool limits_from_vehicle = true;
};

/// Parses YAML over the defaults; relative `config` paths are resolved against base_dir and
/// the config is loaded. Throws node::ParamsError naming the key, or io::IoError.
LearnerServiceParams parse_learner_service_params(std::string_view yaml, const std::string& source,
                                                  const std::filesystem::path& base_dir);
/// Defaults for an empty path. Throws as parse_learner_service_params.
LearnerServiceParams load_learner_service_params(const std::filesystem::path& path);
std::string to_yaml(const LearnerServiceParams& p);

struct LearnerServiceStats {
  std::uint64_t requests = 0;
  std::uint64_t succeeded = 0;
  std::uint64_t failed = 0;
  std::uint64_t progress_published = 0;
  std::uint64_t models_published = 0;
  std::uint64_t fields_published = 0;
  std::uint64_t invalid_requests = 0;  ///< dropped by the transport's validation
  /// The limits the vehicle advertised last (zero when none seen).
  core::VehicleLimits vehicle_limits;
  bool busy = false;
  std::string stage;  ///< of the running request, or the last one
  std::string last_error;
};

/// The service: owns the request server, the progress, model and field publishers, and the
/// node's last model / policy. One request at a time, on the caller's thread (serve_one).
/// A job polls io::stop_requested() after each epoch and stops with kInterrupted.
///
/// Persistence (params.persist_dir non-empty): every published model is also written to
/// persist_dir/last_transition.dvpf, every published field's policy to last_policy.dvpf with
/// its kind in last_field.txt (atomically, after the publication). At construction the service
/// loads what is there, publishes it (latched, versions from 1 again) and uses it as its last
/// model / policy, so a restarted ground station serves the drone the model and field it had,
/// and a reward request needs no new transition model. A file that does not load is logged
/// (file and problem) and skipped; the service starts without it.
class LearnerService {
 public:
  /// The participant must outlive the service. `wall_now_ns` stamps the messages (default:
  /// the system clock, see topics.hpp); `steady_now_ns` times the jobs (the "seconds" of a
  /// reply; default: the monotonic clock). Tests pass their own clocks. Throws
  /// TransportError.
  LearnerService(LearnerServiceParams params, transport::Participant& participant,
                 std::function<std::int64_t()> wall_now_ns = node::system_now_ns,
                 std::function<std::int64_t()> steady_now_ns = node::steady_now_ns);
  ~LearnerService();
  LearnerService(const LearnerService&) = delete;
  LearnerService& operator=(const LearnerService&) = delete;

  /// Waits up to `timeout` for a request, runs it and replies. False when none came.
  bool serve_one(transport::Duration timeout);
  /// Runs one request and returns its reply (sent by serve_one). Never throws for anything
  /// in the request.
  msg::LearnerReply handle(const msg::LearnerRequest& request);

  LearnerServiceStats stats() const;

 private:
  struct Job;
  msg::LearnerReply learn_transition(Job& job);
  msg::LearnerReply learn_reward(Job& job);
  msg::LearnerReply plan(Job& job);
  /// `persist`: also write it to params.persist_dir (false for what was just read from there).
  void publish_field(const io::PolicyBundle& policy, core::PolicyKind kind, bool persist = true);
  void publish_model(const core::DynamicsModel& model, bool persist = true);
  void restore_persisted();
  void progress(const msg::Correlation& c, float fraction, const std::string& stage,
                std::uint32_t iteration, double loss);
  void set_stage(const std::string& stage);

  LearnerServiceParams params_;
  std::function<std::int64_t()> wall_now_ns_;
  std::function<std::int64_t()> steady_now_ns_;
  std::unique_ptr<transport::ServiceServer<msg::LearnerRequest, msg::LearnerReply>> server_;
  std::unique_ptr<transport::Publisher<msg::LearnerProgress>> progress_pub_;
  std::unique_ptr<transport::Publisher<msg::TransitionModel>> model_pub_;
  std::unique_ptr<transport::Publisher<msg::PolicyField>> field_pub_;
  std::unique_ptr<transport::Subscriber<msg::VehicleStatus>> status_sub_;
  std::optional<core::DynamicsModel> last_model_;
  std::optional<io::PolicyBundle> last_policy_;
  /// Provenance of last_model_ / last_policy_ (what the published messages carry).
  msg::Provenance last_model_provenance_;
  msg::Provenance last_policy_provenance_;
  std::uint64_t model_version_ = 0;
  std::uint64_t field_version_ = 0;
  mutable std::mutex mutex_;  // guards stats_ (and its vehicle_limits, set from the status)
  LearnerServiceStats stats_;
};

}  // namespace dvpf::learner
