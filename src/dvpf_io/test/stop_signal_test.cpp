#include "dvpf/io/stop_signal.hpp"

#include <csignal>

#include <gtest/gtest.h>

namespace dvpf::io {
namespace {

// Tests that SIGINT and SIGTERM raise the flag (once installed) and reset clears it.
TEST(StopSignalTest, SignalsRaiseTheFlag) {
  install_stop_handlers();
  reset_stop();
  EXPECT_FALSE(stop_requested());
  std::raise(SIGTERM);
  EXPECT_TRUE(stop_requested());
  EXPECT_EQ(stop_signal(), SIGTERM);
  reset_stop();
  std::raise(SIGINT);
  EXPECT_EQ(stop_signal(), SIGINT);
  reset_stop();
  request_stop();
  EXPECT_TRUE(stop_requested());
  reset_stop();
  EXPECT_EQ(stop_signal(), 0);
}

}  // namespace
}  // namespace dvpf::io
