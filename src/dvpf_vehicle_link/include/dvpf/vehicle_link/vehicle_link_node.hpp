// The vehicle link node: a VehicleBackend (the simulator by default) behind the DDS topics of
// topics.hpp. It owns the CommandWatchdog and the publications; the backend and the
// participant come in through the constructor (in-process transport in unit tests).
//
// Threading: velocity commands arrive on a middleware thread and are only queued there.
// Everything else (watchdog, backend, publishing) runs on the caller of advance(), normally
// the node's vehicle thread started by start(), which paces the backend in (scaled) real time.
//
// The logic is in pure pieces (each unit-tested on its own): CommandWatchdog, Geofence,
// OperatorGate, reported_mode (status_mode.hpp), HeartbeatHealth, RealTimePacer and
// LatencyHistogram. This class adapts DDS and the backend to them.
//
// Clocks: "sim" is the backend's time (advance() steps it); a message stamp is sim time plus
// an offset (StampClock); "system" is CLOCK_REALTIME (operator requests are stamped with it by
// their client); "steady" is CLOCK_MONOTONIC (pacing, latencies, durations).
#pragma once

#include <array>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "dvpf/msg/messages.hpp"
#include "dvpf/node/node_support.hpp"
#include "dvpf/transport/participant.hpp"
#include "dvpf/transport/service.hpp"
#include "dvpf/vehicle_link/command_watchdog.hpp"
#include "dvpf/vehicle_link/geofence.hpp"
#include "dvpf/vehicle_link/heartbeat_health.hpp"
#include "dvpf/vehicle_link/latency_histogram.hpp"
#include "dvpf/vehicle_link/operator_gate.hpp"
#include "dvpf/vehicle_link/params.hpp"
#include "dvpf/vehicle_link/vehicle_backend.hpp"

namespace dvpf::vehicle_link {

/// Counters of a running node (a consistent snapshot).
struct NodeStats {
  std::uint64_t poses_published = 0;
  std::uint64_t publish_failures = 0;  ///< on every topic
  std::uint64_t statuses_published = 0;
  std::uint64_t heartbeats_published = 0;
  std::uint64_t clouds_published = 0;
  std::uint64_t commands_received = 0;
  std::uint64_t commands_accepted = 0;
  std::uint64_t commands_rejected = 0;  ///< by the watchdog (NaN/Inf, beyond the sanity bound)
  /// Refused for their stamp: further than failsafe.max_command_age_s from the latest pose
  /// (stale, e.g. delivered after a link cut, or from the future). Also in the status's
  /// rejected_commands.
  std::uint64_t commands_stale = 0;
  std::uint64_t commands_saturated = 0;        ///< accepted after saturation to a limit
  std::uint64_t failsafe_events = 0;           ///< times the failsafe became active (hold or land)
  std::uint64_t commands_ignored = 0;          ///< valid, during a failsafe landing
  std::uint64_t commands_dropped = 0;          ///< queue overflow (more than 64 between two steps)
  std::uint64_t command_deadlines_missed = 0;  ///< command QoS deadline missed (no sender)
  std::uint64_t backend_errors = 0;            ///< exceptions from the backend, caught and logged
  std::uint64_t lagging_steps = 0;             ///< steps where the loop fell behind real time
  std::int64_t steady_dropped_ns = 0;          ///< steady time those steps lost (not simulated)
  std::int64_t sim_time_ns = 0;                ///< backend time
  std::int64_t steady_elapsed_ns = 0;          ///< steady time the vehicle thread ran
  double real_time_factor = 0.0;               ///< sim time / wall time of the vehicle thread
  double max_step_steady_ms = 0.0;             ///< longest advance() call
  double max_cloud_render_ms = 0.0;            ///< longest camera render (camera thread)
  double max_cloud_publish_ms = 0.0;           ///< longest cloud publish (camera thread)
  std::uint64_t clouds_skipped = 0;  ///< frames replaced before the camera thread took them
  /// Wall time from a command's arrival (middleware callback) to its hand-over to the backend,
  /// over every accepted command: median and p99 (50 us resolution; 0 when none yet).
  double command_apply_median_us = 0.0;
  double command_apply_p99_us = 0.0;
  std::uint64_t command_apply_samples = 0;
  /// Geofence (see geofence.hpp): velocity set points it changed, runs of them (the vehicle
  /// meeting the fence), and breaches beyond its tolerance.
  std::uint64_t geofence_limited_steps = 0;
  std::uint64_t geofence_events = 0;
  std::uint64_t geofence_breaches = 0;
  /// Operator requests (operator_gate.hpp): accepted, refused (stale ones included), emergency
  /// stops, and planner commands not flown because the operator was in control.
  std::uint64_t operator_accepted = 0;
  std::uint64_t operator_refused = 0;
  std::uint64_t operator_stale = 0;
  std::uint64_t emergency_stops = 0;
  std::uint64_t commands_overridden = 0;
  OperatorMode operator_mode = OperatorMode::kAuto;
  FailsafeState failsafe = FailsafeState::kWaiting;
};

/// What the message stamps of a start()ed node are.
enum class StampClock {
  /// Sim time plus the constructor's `stamp_minus_sim_ns` (as when stepped by hand).
  kSim,
  /// The system clock at the vehicle thread's start plus the sim time elapsed since, so at
  /// time scale 1 a pose stamp is the system time of the sample (kept so after a stall).
  kSystemAtStart,
};

class VehicleLinkNode {
 public:
  /// Creates the publishers and the command subscriber on `participant` (which must outlive
  /// the node) and applies the start mode to `backend`. Message stamps are sim (backend) times
  /// plus `stamp_minus_sim_ns` (0 in tests), or anchored to the system clock when the vehicle
  /// thread starts (see start()). Throws TransportError, or std::invalid_argument /
  /// ParamsError for invalid params.
  VehicleLinkNode(const VehicleLinkParams& params, std::unique_ptr<VehicleBackend> backend,
                  transport::Participant& participant, std::int64_t stamp_minus_sim_ns = 0);
  ~VehicleLinkNode();
  VehicleLinkNode(const VehicleLinkNode&) = delete;
  VehicleLinkNode& operator=(const VehicleLinkNode&) = delete;

  /// One step of `dt_sim_ns` backend time: drains queued commands into the watchdog, applies
  /// its set point, steps the backend and publishes what is due. Never throws for a bad message
  /// or a backend error (logs and counts). Not thread-safe: one caller at a time.
  void advance(std::int64_t dt_sim_ns);

  /// Starts the vehicle thread: advance() every params.step_period_s of steady time, and at
  /// once when a command arrives (so it reaches the backend without waiting for the period), by
  /// the steady time elapsed times params.time_scale (at most 50 ms of it per step; beyond that
  /// the simulation lags and `lagging_steps` counts it): RealTimePacer. `stamps` says what the
  /// message stamps are from then on.
  void start(StampClock stamps = StampClock::kSystemAtStart);
  /// Stops and joins the vehicle thread (idempotent; also done by the destructor).
  void stop();

  NodeStats stats() const;

 private:
  void apply(const Setpoint& sp);
  /// The velocity set point through the geofence at the latest position (logs its events).
  Command fenced(const Command& c);
  void backend_error(const char* what, const char* detail);
  void publish_poses();
  void publish_status();
  void publish_heartbeat();
  void publish_cloud();
  msg::VehicleStatus make_status() const;
  std::int64_t stamp_of_sim(std::int64_t t_sim_ns) const { return stamp_minus_sim_ns_ + t_sim_ns; }
  void on_command(const msg::VelocityCommand& m);
  /// Serves the waiting operator requests (vehicle thread). True when one was accepted.
  bool serve_operator();
  OperatorView operator_view() const;
  void run(StampClock stamps);

  VehicleLinkParams params_;
  std::unique_ptr<VehicleBackend> backend_;
  std::int64_t stamp_minus_sim_ns_;  // message stamp = sim time + this
  CommandWatchdog watchdog_;
  Geofence geofence_;
  OperatorGate gate_;
  std::int64_t started_system_ns_;  // at construction: operator requests stamped before are stale
  std::uint64_t operator_stale_ = 0;
  std::uint64_t commands_overridden_ = 0;
  std::uint64_t commands_stale_ = 0;
  std::int64_t last_pose_stamp_ns_ = 0;  // 0: no pose published yet
  // The latest measured position (NaN before the first pose): what the geofence acts on.
  std::array<double, 3> position_m_;

  std::unique_ptr<transport::Publisher<msg::PoseStamped>> pose_pub_;
  std::unique_ptr<transport::Publisher<msg::VehicleStatus>> status_pub_;
  node::HeartbeatPublisher heartbeat_;  // driven: beats at sim time from advance()
  std::unique_ptr<transport::Publisher<msg::PointCloud>> cloud_pub_;
  std::unique_ptr<transport::Subscriber<msg::VelocityCommand>> command_sub_;
  std::unique_ptr<transport::ServiceServer<msg::OperatorRequest, msg::OperatorReply>> operator_;

  // Command mailbox (middleware thread -> vehicle thread).
  std::mutex inbox_mutex_;
  struct Queued {
    Command command;
    std::int64_t stamp_ns = 0;  ///< the command's header stamp (0: unstamped)
    std::int64_t received_steady_ns = 0;
  };
  static constexpr std::size_t kInboxCapacity = 64;
  std::deque<Queued> inbox_;
  std::uint64_t received_ = 0;
  std::uint64_t dropped_ = 0;

  // Vehicle-thread state.
  Setpoint::Kind applied_ = Setpoint::Kind::kNone;
  std::uint64_t last_transitions_ = 0;
  std::int64_t next_status_sim_ns_ = 0;
  std::int64_t next_heartbeat_sim_ns_ = 0;
  std::int64_t next_cloud_sim_ns_ = 0;
  HeartbeatHealth health_;
  // Camera: rendered and published on the camera thread while start()ed, inline otherwise.
  struct CameraWork {
    VehicleBackend::CameraJob job;
    std::int64_t stamp_ns = 0;
  };
  void render_and_publish(CameraWork& work);
  void camera_loop();
  CloudFrame camera_frame_;
  std::thread camera_thread_;
  std::mutex camera_mutex_;
  std::condition_variable camera_cv_;
  std::optional<CameraWork> camera_work_;
  bool camera_stop_ = false;

  mutable std::mutex stats_mutex_;
  NodeStats stats_;
  LatencyHistogram apply_latency_;  // command arrival -> backend (steady clock)

  std::thread thread_;
  std::mutex run_mutex_;
  std::condition_variable run_cv_;
  bool stop_ = false;
  bool command_pending_ = false;  // a command arrived: step early
};

}  // namespace dvpf::vehicle_link
