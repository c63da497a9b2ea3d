// Pose -> command latency bookkeeping (pure; times are arguments): remembers when each pose
// stamp was received and, when a command carrying that stamp arrives, records the difference.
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
  /// Returns true (and records a latency) when the stamp is a remembered pose; a stamp is
  /// matched once (later commands from the same pose are duplicates).
  bool on_command(std::int64_t stamp_ns, std::int64_t received_ns);
  const std::vector<double>& latencies_us() const { return latencies_us_; }
  std::uint64_t unmatched() const { return unmatched_; }
  std::uint64_t duplicates() const { return duplicates_; }

 private:
  std::size_t capacity_;
  std::deque<std::int64_t> order_;
  std::unordered_map<std::int64_t, std::int64_t> received_;  // stamp -> receive time, -1 used
  std::vector<double> latencies_us_;
  std::uint64_t unmatched_ = 0;
  std::uint64_t duplicates_ = 0;
};

}  // namespace dvpf::latency
