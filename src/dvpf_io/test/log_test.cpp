#include "dvpf/io/log.hpp"

#include <sstream>

#include <gtest/gtest.h>

namespace dvpf::io {
namespace {

class LogTest : public ::testing::Test {
 protected:
  void SetUp() override { set_log_stream(&out_); }
  void TearDown() override {
    set_log_stream(nullptr);
    set_log_level(LogLevel::kInfo);
  }
  std::ostringstream out_;
};

// Tests that messages below the level are dropped and others are prefixed with the level.
TEST_F(LogTest, FiltersByLevel) {
  set_log_level(LogLevel::kWarn);
  log_debug("d");
  log_info("i");
  log_warn("w ", 1, ' ', 2.5);
  log_error("e");
  EXPECT_EQ(out_.str(), "[warn] w 1 2.5\n[error] e\n");
  set_log_level(LogLevel::kDebug);
  log_debug("now");
  EXPECT_EQ(out_.str(), "[warn] w 1 2.5\n[error] e\n[debug] now\n");
}

// Tests that level names parse, including the alias, and unknown names throw.
TEST_F(LogTest, ParsesLevelNames) {
  EXPECT_EQ(parse_log_level("debug"), LogLevel::kDebug);
  EXPECT_EQ(parse_log_level("info"), LogLevel::kInfo);
  EXPECT_EQ(parse_log_level("warning"), LogLevel::kWarn);
  EXPECT_EQ(parse_log_level("error"), LogLevel::kError);
  EXPECT_THROW(parse_log_level("verbose"), std::invalid_argument);
  EXPECT_THROW(parse_log_level(""), std::invalid_argument);
}

}  // namespace
}  // namespace dvpf::io
