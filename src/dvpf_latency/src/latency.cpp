#include "dvpf/latency/latency.hpp"

#include <algorithm>
#include <cmath>

namespace dvpf::latency {

LatencySummary summarize_latencies(std::vector<double> v) {
  LatencySummary s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  const auto rank = [&](double q) {
    const auto k = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size())));
    return v[std::min(v.size() - 1, k == 0 ? 0 : k - 1)];
  };
  s.samples = v.size();
  s.median_us = rank(0.5);
  s.p90_us = rank(0.9);
  s.p99_us = rank(0.99);
  s.max_us = v.back();
  s.min_us = v.front();
  return s;
}

void LatencyMatcher::on_pose(std::int64_t stamp_ns, std::int64_t received_ns) {
  if (received_.contains(stamp_ns)) return;
  received_[stamp_ns] = Times{received_ns, -1, false};
  order_.push_back(stamp_ns);
  while (order_.size() > capacity_) {
    received_.erase(order_.front());
    order_.pop_front();
  }
}

bool LatencyMatcher::on_belief(std::int64_t stamp_ns, std::int64_t received_ns) {
  const auto it = received_.find(stamp_ns);
  if (it == received_.end()) return false;
  if (it->second.belief_ns >= 0) return true;  // one belief per stamp counts
  it->second.belief_ns = received_ns;
  pose_to_belief_us_.push_back(static_cast<double>(received_ns - it->second.pose_ns) * 1e-3);
  return true;
}

bool LatencyMatcher::on_command(std::int64_t stamp_ns, std::int64_t received_ns) {
  const auto it = received_.find(stamp_ns);
  if (it == received_.end()) {
    ++unmatched_;
    return false;
  }
  if (it->second.commanded) {
    ++duplicates_;
    return false;
  }
  latencies_us_.push_back(static_cast<double>(received_ns - it->second.pose_ns) * 1e-3);
  if (it->second.belief_ns >= 0) {
    belief_to_command_us_.push_back(static_cast<double>(received_ns - it->second.belief_ns) * 1e-3);
  }
  it->second.commanded = true;
  return true;
}

}  // namespace dvpf::latency
