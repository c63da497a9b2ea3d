// Tests of the latency histogram (latency_histogram.hpp).
#include "dvpf/vehicle_link/latency_histogram.hpp"

#include <gtest/gtest.h>

namespace dvpf::vehicle_link {
namespace {

// Tests that an empty histogram reports 0 and one sample reports its bin's upper edge.
TEST(LatencyHistogramTest, EmptyAndOneSample) {
  LatencyHistogram h;
  EXPECT_EQ(h.samples(), 0U);
  EXPECT_EQ(h.quantile_us(0.5), 0.0);
  h.add(120'000);  // 120 us: bin [100, 150)
  EXPECT_EQ(h.samples(), 1U);
  EXPECT_EQ(h.quantile_us(0.0), 150.0);
  EXPECT_EQ(h.quantile_us(0.5), 150.0);
  EXPECT_EQ(h.quantile_us(1.0), 150.0);
}

// Tests the bin edges, negative latencies (bin 0) and the overflow bin.
TEST(LatencyHistogramTest, EdgesNegativeAndOverflow) {
  LatencyHistogram h;
  h.add(-5);
  EXPECT_EQ(h.quantile_us(1.0), 50.0);
  LatencyHistogram e;
  e.add(49'999);
  EXPECT_EQ(e.quantile_us(1.0), 50.0);
  e.add(50'000);
  EXPECT_EQ(e.quantile_us(1.0), 100.0);
  LatencyHistogram o;
  o.add(3'000'000'000);  // 3 s
  EXPECT_EQ(o.quantile_us(0.5), 50'050.0);
  o.add(49'999'999);  // the last regular bin
  EXPECT_EQ(o.quantile_us(0.5), 50'000.0);
}

// Tests the median and p99 of a known distribution: 98 fast, 2 slow samples.
TEST(LatencyHistogramTest, MedianAndP99) {
  LatencyHistogram h;
  for (int i = 0; i < 98; ++i) h.add(10'000);  // 10 us
  h.add(2'000'000);                            // 2 ms
  h.add(5'000'000);                            // 5 ms
  EXPECT_EQ(h.samples(), 100U);
  EXPECT_EQ(h.quantile_us(0.5), 50.0);
  EXPECT_EQ(h.quantile_us(0.98), 50.0);     // rank 98
  EXPECT_EQ(h.quantile_us(0.99), 2'050.0);  // rank 99
  EXPECT_EQ(h.quantile_us(1.0), 5'050.0);   // rank 100
  // Monotone in q.
  double last = 0.0;
  for (double q = 0.0; q <= 1.0; q += 0.01) {
    EXPECT_GE(h.quantile_us(q), last) << q;
    last = h.quantile_us(q);
  }
}

}  // namespace
}  // namespace dvpf::vehicle_link
