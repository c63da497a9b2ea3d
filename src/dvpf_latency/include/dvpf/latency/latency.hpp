// Pose -> command latency bookkeeping (pure; times are arguments): remembers when each pose
// stamp was received and, when a command carrying that stamp arrives, records the difference.
// With beliefs (the tracker stamps each belief with the pose it corrected with) it also splits
// the path into its two hops: pose -> belief (the belief tracker: its filter step and one DDS
// hop) and belief -> command (the planner: its compute and one DDS hop); the probe's own hop
// from each publisher appears on both sides of each difference and cancels (to the jitter).
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <string>
#include <unordered_map>
#include <vector>

namespace dvpf::latency {

struct LatencySummary {
  std::size_t samples = 0;
  double median_us = 0.0;
  double p90_us = 0.0;
  double p99_us = 0.0;
  double max_us = 0.0;
  double min_us = 0.0;
};

/// Nearest-rank percentile summary of latencies in microseconds (all zero when empty).
LatencySummary summarize_latencies(std::vector<double> latencies_us);

class LatencyMatcher {
 public:
  /// Remembers the last `capacity` pose stamps.
  explicit LatencyMatcher(std::size_t capacity = 4096) : capacity_(capacity) {}
  void on_pose(std::int64_t stamp_ns, std::int64_t received_ns);
  /// A belief carrying a pose's stamp: records pose -> belief once per stamp (and remembers it
  /// for the command). Returns true when the stamp is a remembered pose.
  bool on_belief(std::int64_t stamp_ns, std::int64_t received_ns);
  /// Returns true (and records a latency) when the stamp is a remembered pose; a stamp is
  /// matched once (later commands from the same pose are duplicates). Also records belief ->
  /// command when a belief of that stamp came first.
  bool on_command(std::int64_t stamp_ns, std::int64_t received_ns);
  /// Pose -> command (end to end, per command).
  const std::vector<double>& latencies_us() const { return latencies_us_; }
  /// Pose -> belief (per belief) and belief -> command (per command whose belief was seen).
  const std::vector<double>& pose_to_belief_us() const { return pose_to_belief_us_; }
  const std::vector<double>& belief_to_command_us() const { return belief_to_command_us_; }
  std::uint64_t unmatched() const { return unmatched_; }
  std::uint64_t duplicates() const { return duplicates_; }

 private:
  std::size_t capacity_;
  std::deque<std::int64_t> order_;
  struct Times {
    std::int64_t pose_ns = 0;
    std::int64_t belief_ns = -1;  ///< -1: no belief of this stamp yet
    bool commanded = false;       ///< a command of this stamp was matched
  };
  std::unordered_map<std::int64_t, Times> received_;  // pose stamp -> receive times
  std::vector<double> latencies_us_;
  std::vector<double> pose_to_belief_us_;
  std::vector<double> belief_to_command_us_;
  std::uint64_t unmatched_ = 0;
  std::uint64_t duplicates_ = 0;
};

}  // namespace dvpf::latency
