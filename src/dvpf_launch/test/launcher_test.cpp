// Tests of the dvpf_launch executable with small /bin/sh children: prefixing, fail-fast,
// respawn, clean stop, SIGKILL escalation, environment and missing executables. Every wait is
// a condition with a timeout.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "dvpf/testing/temp_dir.hpp"

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

std::string read_file(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

int count(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t pos = text.find(what); pos != std::string::npos;
       pos = text.find(what, pos + what.size())) {
    ++n;
  }
  return n;
}

// dvpf_launch as a child process with stdout and stderr in files.
class Launch {
 public:
  Launch(const fs::path& dir, const std::string& yaml, std::vector<std::string> extra = {})
      : out_(dir / "out.txt"), err_(dir / "err.txt") {
    const fs::path file = dir / "launch.yaml";
    std::ofstream(file) << yaml;
    std::vector<std::string> args{DVPF_LAUNCH_EXE, file.string()};
    args.insert(args.end(), extra.begin(), extra.end());
    started_ = Clock::now();
    pid_ = fork();
    if (pid_ == 0) {
      const int o = open(out_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      const int e = open(err_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      dup2(o, 1);
      dup2(e, 2);
      std::vector<char*> argv;
      for (std::string& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      execv(argv[0], argv.data());
      _exit(127);
    }
  }
  ~Launch() {
    if (!exited_) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }
  /// Waits for the launcher to exit; its exit status, or -1 on timeout.
  int wait(Clock::duration timeout) {
    const auto deadline = Clock::now() + timeout;
    while (!exited_) {
      int st = 0;
      if (waitpid(pid_, &st, WNOHANG) == pid_) {
        exited_ = true;
        elapsed_ = Clock::now() - started_;
        status_ = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
        break;
      }
      if (Clock::now() >= deadline) return -1;
      std::this_thread::sleep_for(5ms);
    }
    return status_;
  }
  /// Waits until stdout contains `text`.
  bool wait_for_output(const std::string& text, Clock::duration timeout) {
    const auto deadline = Clock::now() + timeout;
    while (out().find(text) == std::string::npos) {
      if (Clock::now() >= deadline) return false;
      std::this_thread::sleep_for(5ms);
    }
    return true;
  }
  void signal(int sig) { kill(pid_, sig); }
  std::string out() const { return read_file(out_); }
  std::string err() const { return read_file(err_); }
  double elapsed_s() const { return std::chrono::duration<double>(elapsed_).count(); }
  std::string dump() const { return "---- stdout\n" + out() + "---- stderr\n" + err(); }

 private:
  fs::path out_;
  fs::path err_;
  pid_t pid_ = -1;
  bool exited_ = false;
  int status_ = -1;
  Clock::time_point started_;
  Clock::duration elapsed_{};
};

class LauncherTest : public ::testing::Test {
 protected:
  // A node running `/bin/sh -c script`.
  static std::string sh_node(const std::string& name, const std::string& script,
                             const std::string& more = "") {
    return "  - name: " + name + "\n    executable: /bin/sh\n    args: [-c, '" + script + "']\n" +
           more;
  }

  dvpf::testing::TempDir tmp_{"dvpf_launch_test"};
  const fs::path dir_ = tmp_.path();
};

// A long-running shell child that reports SIGINT and exits 0.
const std::string kPolite =
    "trap \"echo got INT; exit 0\" INT; echo ready; while true; do sleep 0.02; done";
// kPolite that also creates `ready_file` once its trap is set, so that another node can wait
// for it (a SIGINT that comes before the trap would kill the shell, not make it say so).
std::string polite(const std::string& ready_file) {
  return "trap \"echo got INT; exit 0\" INT; touch " + ready_file +
         "; echo ready; while true; do sleep 0.02; done";
}
// Shell code that waits (polling; the test's own timeout bounds it) until `file` exists.
std::string wait_for_file(const std::string& file) {
  return "while [ ! -e " + file + " ]; do sleep 0.01; done; ";
}

// Tests that stdout and stderr lines are prefixed with the node name, partial last lines too.
TEST_F(LauncherTest, PrefixesEveryLineWithTheNodeName) {
  Launch l(dir_, "nodes:\n" +
                     sh_node("alpha", "echo one; echo two; echo oops >&2; printf partial",
                             "    oneshot: true\n") +
                     sh_node("beta", "echo three", "    oneshot: true\n"));
  ASSERT_EQ(l.wait(10s), 0) << l.dump();
  const std::string out = l.out();
  // Lines of one node keep their order; nodes interleave.
  EXPECT_LT(out.find("[alpha] one\n"), out.find("[alpha] two\n")) << l.dump();
  EXPECT_NE(out.find("[alpha] two\n"), std::string::npos) << l.dump();
  EXPECT_NE(out.find("[alpha] partial\n"), std::string::npos) << l.dump();
  EXPECT_NE(out.find("[beta] three\n"), std::string::npos) << l.dump();
  EXPECT_NE(l.err().find("[alpha] oops\n"), std::string::npos) << l.dump();
  EXPECT_NE(l.err().find("[launch] every node finished"), std::string::npos) << l.dump();
}

// Tests that a dying node stops the others and makes the launcher exit 1 naming it.
TEST_F(LauncherTest, FailsFastWhenANodeDies) {
  const std::string ready = (dir_ / "steady.ready").string();
  Launch l(dir_, "nodes:\n" + sh_node("steady", polite(ready)) +
                     sh_node("crasher", wait_for_file(ready) + "echo bye; exit 3"));
  ASSERT_EQ(l.wait(15s), 1) << l.dump();
  EXPECT_TRUE(std::regex_search(l.err(), std::regex("node 'crasher' exited with status 3")))
      << l.dump();
  EXPECT_NE(l.out().find("[steady] got INT"), std::string::npos) << l.dump();
  EXPECT_NE(l.err().find("node 'steady' exited with status 0"), std::string::npos) << l.dump();
  EXPECT_LT(l.elapsed_s(), 5.0);
}

// Tests that a node killed by a signal is reported with the signal.
TEST_F(LauncherTest, ReportsANodeKilledByASignal) {
  const std::string ready = (dir_ / "steady.ready").string();
  Launch l(dir_, "nodes:\n" + sh_node("steady", polite(ready)) +
                     sh_node("victim", wait_for_file(ready) + "kill -9 $$"));
  ASSERT_EQ(l.wait(15s), 1) << l.dump();
  EXPECT_NE(l.err().find("node 'victim' was killed by signal 9"), std::string::npos) << l.dump();
}

// Tests that a respawning node is restarted up to its limit, then the launcher fails fast.
TEST_F(LauncherTest, RespawnsUpToTheLimitThenFailsFast) {
  Launch l(dir_, "nodes:\n" + sh_node("steady", kPolite) +
                     sh_node("flaky", "echo run; exit 1",
                             "    respawn: true\n    respawn_limit: 2\n"
                             "    respawn_delay_s: 0.05\n"));
  ASSERT_EQ(l.wait(15s), 1) << l.dump();
  EXPECT_EQ(count(l.out(), "[flaky] run\n"), 3) << l.dump();
  EXPECT_EQ(count(l.err(), "respawning in"), 2) << l.dump();
  EXPECT_NE(l.err().find("(respawn limit 2 reached)"), std::string::npos) << l.dump();
}

// Tests that a node that recovers after respawns keeps running until a clean stop.
TEST_F(LauncherTest, KeepsARecoveredNodeRunning) {
  const std::string counter = (dir_ / "count").string();
  Launch l(dir_, "nodes:\n" +
                     sh_node("recovering",
                             "n=$(cat " + counter +
                                 " 2>/dev/null || echo 0); n=$((n+1)); echo $n > " + counter +
                                 "; echo attempt $n; if [ $n -lt 3 ]; then exit 1; fi; " + kPolite,
                             "    respawn: true\n    respawn_limit: 5\n    respawn_delay_s: 0\n"));
  ASSERT_TRUE(l.wait_for_output("[recovering] ready", 10s)) << l.dump();
  l.signal(SIGTERM);
  ASSERT_EQ(l.wait(10s), 0) << l.dump();
  EXPECT_NE(l.out().find("[recovering] attempt 3"), std::string::npos) << l.dump();
  EXPECT_NE(l.out().find("[recovering] got INT"), std::string::npos) << l.dump();
}

// Tests that Ctrl-C sends SIGINT to every node and exits 0 when all stop in time.
TEST_F(LauncherTest, StopsAllNodesCleanlyOnSigint) {
  Launch l(dir_, "nodes:\n" + sh_node("a", kPolite) + sh_node("b", kPolite));
  ASSERT_TRUE(l.wait_for_output("[a] ready", 10s)) << l.dump();
  ASSERT_TRUE(l.wait_for_output("[b] ready", 10s)) << l.dump();
  l.signal(SIGINT);
  ASSERT_EQ(l.wait(10s), 0) << l.dump();
  EXPECT_NE(l.out().find("[a] got INT"), std::string::npos) << l.dump();
  EXPECT_NE(l.out().find("[b] got INT"), std::string::npos) << l.dump();
}

// Tests that a node ignoring SIGINT is killed after the stop timeout (and the exit is 1).
TEST_F(LauncherTest, KillsANodeThatIgnoresSigintAfterTheTimeout) {
  Launch l(dir_,
           "stop_timeout_s: 0.5\nnodes:\n" + sh_node("polite", kPolite) +
               sh_node("stubborn", "trap \"\" INT; echo ready; while true; do sleep 0.02; done"));
  ASSERT_TRUE(l.wait_for_output("[stubborn] ready", 10s)) << l.dump();
  ASSERT_TRUE(l.wait_for_output("[polite] ready", 10s)) << l.dump();
  const auto t0 = Clock::now();
  l.signal(SIGINT);
  ASSERT_EQ(l.wait(10s), 1) << l.dump();
  const double stop_s = std::chrono::duration<double>(Clock::now() - t0).count();
  EXPECT_GT(stop_s, 0.45);
  EXPECT_LT(stop_s, 3.0);
  EXPECT_NE(l.err().find("node 'stubborn' did not stop within 0.5 s: SIGKILL"), std::string::npos)
      << l.dump();
  EXPECT_NE(l.out().find("[polite] got INT"), std::string::npos) << l.dump();
}

// Tests the environment (file env, node env, DVPF_DDS, DVPF_DOMAIN_ID) and --params.
TEST_F(LauncherTest, PassesEnvironmentVendorDomainAndParams) {
  std::ofstream(dir_ / "p.yaml") << "a: 1\n";
  Launch l(dir_, "dds: fastdds\ndomain_id: 7\nenv: {FOO: file, BAR: file}\nnodes:\n" +
                     sh_node("n1", "echo env $DVPF_DDS $DVPF_DOMAIN_ID $FOO $BAR; echo args \"$@\"",
                             "    env: {BAR: node}\n    params: p.yaml\n    oneshot: true\n") +
                     sh_node("n2", "echo env $DVPF_DDS $DVPF_DOMAIN_ID",
                             "    dds: cyclonedds\n    domain_id: 9\n    oneshot: true\n"));
  ASSERT_EQ(l.wait(10s), 0) << l.dump();
  EXPECT_NE(l.out().find("[n1] env fastdds 7 file node\n"), std::string::npos) << l.dump();
  // sh -c takes the first extra argument as $0: "--params" is $0, the path is "$@".
  EXPECT_NE(l.out().find("[n1] args " + fs::canonical(dir_ / "p.yaml").string()), std::string::npos)
      << l.dump();
  EXPECT_NE(l.out().find("[n2] env cyclonedds 9\n"), std::string::npos) << l.dump();
}

// Tests that a missing executable is a clear error and nothing is started.
TEST_F(LauncherTest, RefusesToStartWhenAnExecutableIsMissing) {
  const std::string marker = (dir_ / "started").string();
  Launch l(dir_, "nodes:\n" + sh_node("ok", "touch " + marker + "; sleep 5") +
                     "  - name: planner\n    executable: dvpf_no_such_planner\n"
                     "    package: dvpf_planner\n");
  ASSERT_EQ(l.wait(10s), 2) << l.dump();
  EXPECT_TRUE(std::regex_search(
      l.err(), std::regex("node 'planner': executable 'dvpf_no_such_planner' not found on PATH")))
      << l.dump();
  EXPECT_NE(l.err().find("build and install package 'dvpf_planner'"), std::string::npos)
      << l.dump();
  EXPECT_NE(l.err().find("nothing started"), std::string::npos) << l.dump();
  EXPECT_FALSE(fs::exists(marker));
}

// Tests that --check prints the resolved command lines without starting anything.
TEST_F(LauncherTest, CheckPrintsCommandLines) {
  Launch l(dir_, "nodes:\n" + sh_node("x", "exit 5"), {"--check"});
  ASSERT_EQ(l.wait(10s), 0) << l.dump();
  EXPECT_NE(l.out().find("x: /bin/sh -c exit 5"), std::string::npos) << l.dump();
}

}  // namespace
