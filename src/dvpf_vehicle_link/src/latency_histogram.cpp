#include "dvpf/vehicle_link/latency_histogram.hpp"

#include <algorithm>
#include <cmath>

namespace dvpf::vehicle_link {

void LatencyHistogram::add(std::int64_t latency_ns) {
  const std::int64_t bin =
      std::clamp<std::int64_t>(latency_ns / kBinWidthNs, 0, static_cast<std::int64_t>(kBins));
  ++bins_[static_cast<std::size_t>(bin)];
  ++samples_;
}

double LatencyHistogram::quantile_us(double q) const {
  if (samples_ == 0) return 0.0;
  const double bin_us = static_cast<double>(kBinWidthNs) * 1e-3;
  const auto rank =
      std::max<std::uint64_t>(static_cast<std::uint64_t>(std::ceil(std::clamp(q, 0.0, 1.0) *
                                                                   static_cast<double>(samples_))),
                              1);
  std::uint64_t seen = 0;
  for (std::size_t b = 0; b < bins_.size(); ++b) {
    seen += bins_[b];
    if (seen >= rank) return bin_us * static_cast<double>(b + 1);
  }
  return bin_us * static_cast<double>(bins_.size());
}

}  // namespace dvpf::vehicle_link
