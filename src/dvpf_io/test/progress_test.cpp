#include "dvpf/io/progress.hpp"

#include <sstream>

#include <gtest/gtest.h>

#include "dvpf/io/log.hpp"

namespace dvpf::io {
namespace {

// Tests the line format with an injected clock, including the estimate of the time left.
TEST(ProgressLineTest, FormatsWithInjectedClock) {
  double now = 100.0;
  ProgressLine p("epoch", 4, [&] { return now; });
  now = 102.0;
  EXPECT_EQ(p.format(1, "loss 0.5"), "epoch 1/4 (25%) loss 0.5 [2.0 s, eta 6.0 s]");
  std::ostringstream out;
  set_log_stream(&out);
  p.update(2);
  set_log_stream(nullptr);
  EXPECT_EQ(out.str(), "[info] epoch 2/4 (50%) [2.0 s, eta 2.0 s]\n");
  ProgressLine open("rows", 0, [&] { return now; });
  EXPECT_EQ(open.format(7, ""), "rows 7 [0.0 s]");
}

}  // namespace
}  // namespace dvpf::io
