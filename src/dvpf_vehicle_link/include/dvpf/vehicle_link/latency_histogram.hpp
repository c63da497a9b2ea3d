// A fixed histogram of latencies (50 us bins up to 50 ms, one overflow bin): the vehicle link
// times each accepted command from its arrival to its hand-over to the backend. No
// allocation; adding is O(1), a quantile O(bins).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace dvpf::vehicle_link {

class LatencyHistogram {
 public:
  static constexpr std::int64_t kBinWidthNs = 50'000;
  static constexpr std::size_t kBins = 1000;  ///< plus one overflow bin (>= 50 ms)

  /// Counts one latency (a negative one, a clock step, counts as 0).
  void add(std::int64_t latency_ns);
  std::uint64_t samples() const { return samples_; }
  /// The upper edge (us) of the bin holding the q-quantile (q in [0, 1]; the sample of rank
  /// ceil(q * samples), at least the first); 0 when empty. The overflow bin's upper edge is
  /// reported as 50.05 ms.
  double quantile_us(double q) const;

 private:
  std::array<std::uint64_t, kBins + 1> bins_{};
  std::uint64_t samples_ = 0;
};

}  // namespace dvpf::vehicle_link
