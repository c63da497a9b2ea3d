// The clock a node reads "now" from (ROS 2's use_sim_time): the system clock, or the time on
// topics::kClock that `dvpf_bag play --clock` (or a simulator) publishes.
//
// Which nodes read it: every stamp a node makes itself (heartbeats, the learner service's
// models, fields and replies, the recorder's message times with `--use-sim-time`). The belief
// tracker and the planner make no stamps of their own: their time is the stamps of the poses
// and beliefs they receive, so a replay at any rate drives them consistently with or without
// sim time. The vehicle link is a time source (the simulator or the vehicle) and has no sim
// time. Durations a node measures for itself (heartbeat period, job run time, timeouts) stay
// on the steady clock: they are properties of the process, not of the experiment.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>

#include "dvpf/msg/messages.hpp"
#include "dvpf/transport/participant.hpp"

namespace dvpf::node {

class NodeClock {
 public:
  /// The system clock (CLOCK_REALTIME, the stamp clock of every topic, see topics.hpp).
  NodeClock();
  /// Sim time: "now" is the last msg::Clock received on topics::kClock through `participant`
  /// (which must outlive the clock); 0 until the first one arrives (time has not started, as
  /// in ROS 2). A clock that goes back (a looped replay) is followed.
  explicit NodeClock(transport::Participant& participant);
  ~NodeClock();
  NodeClock(const NodeClock&) = delete;
  NodeClock& operator=(const NodeClock&) = delete;

  /// A process-wide system clock, for code that is given no clock.
  static const NodeClock& system();

  /// Nanoseconds: system clock, or the sim time.
  std::int64_t now_ns() const;
  bool sim() const { return static_cast<bool>(subscriber_); }
  /// Clock messages received (0 for the system clock).
  std::uint64_t received() const { return state_->received.load(); }
  /// Clock publishers matched (sim time; 0 for the system clock).
  int matched_publishers() const { return subscriber_ ? subscriber_->matched_publishers() : 0; }
  /// True once time has started: always for the system clock; for sim time when the first
  /// clock message has arrived (waits up to `timeout` for it).
  bool wait_started(std::chrono::nanoseconds timeout) const;

 private:
  struct State {
    std::atomic<std::int64_t> now_ns{0};
    std::atomic<std::uint64_t> received{0};
  };
  std::shared_ptr<State> state_;
  std::unique_ptr<transport::Subscriber<msg::Clock>> subscriber_;
};

/// Parses a boolean environment value ("1", "true", "yes", "on" / "0", "false", "no", "off",
/// any case). Throws std::invalid_argument naming `name` and the value otherwise.
bool parse_bool_env(const char* name, const char* value);

}  // namespace dvpf::node
