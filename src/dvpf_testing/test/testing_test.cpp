// Tests of the test support itself: a helper that passes whatever happens is worse than none.
#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "dvpf/testing/expect_throw.hpp"
#include "dvpf/testing/node_process.hpp"
#include "dvpf/testing/temp_dir.hpp"

namespace dvpf::testing {
namespace {

// Tests that each TempDir is a fresh, distinct, existing folder, and that it is removed with its
// contents.
TEST(TempDirTest, FreshDistinctAndRemoved) {
  std::filesystem::path kept;
  {
    TempDir a("dvpf_testing_test"), b("dvpf_testing_test");
    EXPECT_NE(a.path(), b.path());
    EXPECT_TRUE(std::filesystem::is_directory(a.path()));
    EXPECT_TRUE(std::filesystem::is_empty(a.path()));
    const auto f = a.write("sub/dir/file.txt", std::string("x\0y", 3));
    EXPECT_EQ(f, a / "sub/dir/file.txt");
    EXPECT_EQ(std::filesystem::file_size(f), 3u);
    kept = a.path();
  }
  EXPECT_FALSE(std::filesystem::exists(kept));
}

// Tests that a kept TempDir stays on disk with its contents.
TEST(TempDirTest, KeptFolderStays) {
  std::filesystem::path kept;
  {
    TempDir a("dvpf_testing_test");
    a.write("log.txt", "x");
    a.keep();
    kept = a.path();
  }
  EXPECT_TRUE(std::filesystem::exists(kept / "log.txt"));
  std::filesystem::remove_all(kept);
}

// Tests that error_of gives the message of the expected type and "" when nothing is thrown.
TEST(ExpectThrowTest, ErrorOfGivesTheMessage) {
  EXPECT_EQ(error_of<std::invalid_argument>([] { throw std::invalid_argument("gamma = 2"); }),
            "gamma = 2");
  EXPECT_EQ(error_of<std::invalid_argument>([] {}), "");
}

// Tests that EXPECT_THROW_MATCHING fails when nothing is thrown, when the text is missing and
// when another exception type is thrown, and passes on the right type and text.
TEST(ExpectThrowTest, MatchingFailsWhenItShould) {
  EXPECT_THROW_MATCHING(throw std::runtime_error("lattice.x.bins = 1: at least 2"),
                        std::runtime_error, "lattice.x.bins");
  EXPECT_NONFATAL_FAILURE(EXPECT_THROW_MATCHING((void)0, std::runtime_error, "x"), "did not throw");
  EXPECT_NONFATAL_FAILURE(
      EXPECT_THROW_MATCHING(throw std::runtime_error("other"), std::runtime_error, "gamma"),
      "without \"gamma\"");
  EXPECT_NONFATAL_FAILURE(
      EXPECT_THROW_MATCHING(throw std::logic_error("gamma"), std::invalid_argument, "gamma"),
      "another exception");
}

// Tests that NodeGroup::restart kills the running process, starts the same command line again
// in its place (a new process, the new log) and refuses an unknown name.
TEST(NodeGroupTest, RestartReplacesTheProcessInPlace) {
  TempDir dir("dvpf_testing_test");
  NodeGroup group;
  NodeProcess& first = group.start("sleeper", {"/bin/sleep", "30"}, dir / "sleeper.log");
  group.start("other", {"/bin/sleep", "30"}, dir / "other.log");
  const pid_t old_pid = first.pid();
  ASSERT_TRUE(first.alive());
  NodeProcess& again = group.restart("sleeper", dir / "sleeper.2.log");
  EXPECT_NE(again.pid(), old_pid);
  EXPECT_TRUE(again.alive());
  EXPECT_EQ(again.args(), (std::vector<std::string>{"/bin/sleep", "30"}));
  EXPECT_EQ(again.log_path(), dir / "sleeper.2.log");
  EXPECT_EQ(group.find("sleeper"), &again);
  EXPECT_EQ((*group.begin())->name(), "sleeper");  // its place in the start order
  EXPECT_EQ(::kill(old_pid, 0), -1);               // the old one is gone (reaped)
  EXPECT_THROW(group.restart("nobody", dir / "x.log"), std::invalid_argument);
  group.tear_down(false, std::chrono::seconds(5));
}

}  // namespace
}  // namespace dvpf::testing
