// dvpf_learner_client against dvpf_learner_service, both as processes over Cyclone DDS on
// domain ids leased for the test (DomainLease; one with no service): a transition request succeeds
// and prints the reply's metrics, a request the service fails exits 1 with its message, no service
// exits 3 after --server-timeout, bad arguments exit 2.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "dvpf/transport/domain_lease.hpp"
#include "test_util.hpp"

namespace {

using namespace std::chrono_literals;

std::string slurp(const std::filesystem::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// Waits up to `timeout` for `pid` to exit; its wait status, or nullopt after SIGKILL (and a
// test failure naming `what`) when it did not exit in time.
std::optional<int> wait_exit(pid_t pid, std::chrono::steady_clock::duration timeout,
                             const std::string& what) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  int status = 0;
  for (;;) {
    const pid_t r = waitpid(pid, &status, WNOHANG);
    if (r == pid) return status;
    if (r < 0) {
      ADD_FAILURE() << what << ": waitpid failed";
      return std::nullopt;
    }
    if (std::chrono::steady_clock::now() >= deadline) break;
    std::this_thread::sleep_for(10ms);
  }
  kill(pid, SIGKILL);
  waitpid(pid, &status, 0);
  ADD_FAILURE() << what << " did not exit within "
                << std::chrono::duration_cast<std::chrono::seconds>(timeout).count()
                << " s (killed)";
  return std::nullopt;
}

// Runs exe with args, stdout and stderr to `out` and `err`; returns the exit status (-1 when
// it did not exit normally). The client bounds its own run time (--timeout, --server-timeout);
// this wait is bounded too (300 s, then SIGKILL and a failure).
int run(const std::string& exe, const std::vector<std::string>& args,
        const std::filesystem::path& out, const std::filesystem::path& err) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::freopen(out.c_str(), "w", stdout);
    std::freopen(err.c_str(), "w", stderr);
    std::vector<char*> argv{const_cast<char*>(exe.c_str())};
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(exe.c_str(), argv.data());
    _exit(127);
  }
  if (pid < 0) return -1;
  const std::optional<int> status = wait_exit(pid, 300s, exe);
  return status && WIFEXITED(*status) ? WEXITSTATUS(*status) : -1;
}

class LearnerClientDdsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::random_device rd;
    dir_ = std::filesystem::temp_directory_path() / ("dvpf_client_dds_" + std::to_string(rd()));
    std::filesystem::create_directories(dir_);
    dvpf::learner::testing::write_circle_csv(dir_ / "circle.csv", 1200);
    dvpf::learner::testing::write_small_config(dir_ / "small.yaml", 2);
    std::ofstream(dir_ / "svc.yaml") << "node_name: learner_client_test\nconfig: small.yaml\n"
                                        "output_dir: "
                                     << (dir_ / "out").string() << "\n";
  }
  void TearDown() override {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  std::string client(const std::vector<std::string>& args, int* status) {
    *status = run(DVPF_LEARNER_CLIENT_EXE, args, dir_ / "client.out", dir_ / "client.err");
    return slurp(dir_ / "client.out") + slurp(dir_ / "client.err");
  }
  std::filesystem::path dir_;
};

// Tests a successful request, a failed one and bad arguments against a running service.
TEST_F(LearnerClientDdsTest, SendsRequestsAndReportsReplies) {
  const std::string exe = DVPF_LEARNER_SERVICE_EXE;
  const std::string params = (dir_ / "svc.yaml").string();
  const std::string log = (dir_ / "service.log").string();
  const dvpf::transport::DomainLease lease;
  const std::string domain = lease.id_string();
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    std::freopen(log.c_str(), "w", stderr);
    execl(exe.c_str(), exe.c_str(), "--params", params.c_str(), "--dds", "cyclonedds",
          "--domain-id", domain.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = -1;
  std::string out = client({"--kind", "transition", "--demos", (dir_ / "circle.csv").string(),
                            "--dds", "cyclonedds", "--domain-id", domain, "--timeout", "120"},
                           &status);
  EXPECT_EQ(status, 0) << out;
  EXPECT_NE(out.find("result: "), std::string::npos) << out;
  EXPECT_NE(out.find("table1_all: "), std::string::npos) << out;
  EXPECT_NE(out.find("progress "), std::string::npos) << out;

  out = client({"--kind", "transition", "--demos", (dir_ / "missing.csv").string(), "--dds",
                "cyclonedds", "--domain-id", domain, "--timeout", "60"},
               &status);
  EXPECT_EQ(status, 1) << out;
  EXPECT_NE(out.find("missing.csv"), std::string::npos) << out;

  out = client({"--kind", "dream", "--domain-id", domain}, &status);
  EXPECT_EQ(status, 2) << out;
  EXPECT_NE(out.find("--kind: 'dream'"), std::string::npos) << out;
  out = client({"--kind", "reward", "--param", "epochs", "--domain-id", domain}, &status);
  EXPECT_EQ(status, 2) << out;
  EXPECT_NE(out.find("expected KEY=VALUE"), std::string::npos) << out;

  ASSERT_EQ(kill(pid, SIGTERM), 0);
  const std::optional<int> node_status = wait_exit(pid, 30s, "the service after SIGTERM");
  ASSERT_TRUE(node_status.has_value()) << slurp(log);
  EXPECT_TRUE(WIFEXITED(*node_status));
  EXPECT_EQ(WEXITSTATUS(*node_status), 0) << slurp(log);
}

// Tests that without a service the client gives up after --server-timeout with status 3.
TEST_F(LearnerClientDdsTest, NoServiceTimesOut) {
  const dvpf::transport::DomainLease empty;  // nobody else is on it: no service answers
  int status = -1;
  const auto t0 = std::chrono::steady_clock::now();
  const std::string out = client({"--kind", "transition", "--demos", "x.csv", "--dds", "cyclonedds",
                                  "--domain-id", empty.id_string(), "--server-timeout", "1"},
                                 &status);
  EXPECT_EQ(status, 3) << out;
  EXPECT_NE(out.find("no learner service answered within 1 s"), std::string::npos) << out;
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(30));
}

}  // namespace
