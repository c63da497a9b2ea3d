// End-to-end: runs the dvpf_learn executable on a synthetic CSV and checks its outputs.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "dvpf/core/angle.hpp"
#include "dvpf/io/atomic_file.hpp"
#include "dvpf/io/model_file.hpp"

namespace dvpf::learner {
namespace {

const std::string kExe = DVPF_LEARN_EXE;

class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::random_device rd;
    dir_ = std::filesystem::temp_directory_path() / ("dvpf_learn_cli_" + std::to_string(rd()));
    std::filesystem::create_directories(dir_);
    // 20 s of a square-ish flight at 100 Hz: +x, +y, -x, -y legs and a climb, with yaw turning.
    std::ofstream csv(dir_ / "demo.csv");
    csv << "k,t,x,y,z,yaw\n";
    for (int k = 0; k <= 2000; ++k) {
      const double t = 0.01 * k;
      const double phi = t * core::kTwoPi / 10.0;
      csv << k << ',' << t << ',' << 1.2 * std::cos(phi) << ',' << 1.2 * std::sin(phi) << ','
          << 0.6 + 0.02 * t << ',' << std::remainder(phi + 1.57, core::kTwoPi) << '\n';
    }
  }
  void TearDown() override {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  int run(const std::string& args) {
    const std::string cmd = kExe + " " + args + " > " + (dir_ / "stdout.txt").string() + " 2> " +
                            (dir_ / "stderr.txt").string();
    const int status = std::system(cmd.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  std::string file(const std::string& name) { return io::read_file(dir_ / name); }
  // The file's text, "" while it does not exist yet.
  std::string file_if_any(const std::string& name) {
    return std::filesystem::exists(dir_ / name) ? file(name) : std::string();
  }
  std::filesystem::path dir_;
};

// Tests that `dvpf_learn transition` trains, prints Table 1, writes a loadable model and the
// metrics JSON with every action key.
TEST_F(CliTest, TransitionWritesModelAndMetrics) {
  const std::string d = dir_.string();
  ASSERT_EQ(run("transition --demos " + d + "/demo.csv --out " + d + "/m.dvpf --json " + d +
                "/metrics.json --epochs 3 --seed 5 --log-level info"),
            0)
      << file("stderr.txt");
  EXPECT_NE(file("stdout.txt").find("Table 1"), std::string::npos);
  EXPECT_NE(file("stderr.txt").find("[info] epoch 3/3 (100%)"), std::string::npos)
      << file("stderr.txt");
  const core::DynamicsModel m = io::load_dynamics_model(dir_ / "m.dvpf");
  EXPECT_DOUBLE_EQ(m.dt_s, 0.0625);
  const std::string j = file("metrics.json");
  for (const char* key : {"[+]x", "-x", "[+]y", "-y", "[+]z", "-z", "[+]yaw", "-yaw", "all"}) {
    std::string pattern = "\"";
    pattern += key;
    pattern += "\": (null|-?[0-9.e+-]+)";
    EXPECT_TRUE(std::regex_search(j, std::regex(pattern))) << key << " in\n" << j;
  }
  std::smatch all;
  ASSERT_TRUE(std::regex_search(j, all, std::regex("\"all\": ([0-9.e+-]+)"))) << j;
  EXPECT_GT(std::stod(all[1]), 0.8);
  std::smatch samples;
  ASSERT_TRUE(std::regex_search(j, samples, std::regex("\"samples\": ([0-9]+)")));
  EXPECT_GT(std::stoi(samples[1]), 250);
  // This flight never descends: -z has no samples and is null.
  EXPECT_NE(j.find("\"-z\": null"), std::string::npos) << j;
}

// Tests that settings files are applied (--params then --lattice, flags last).
TEST_F(CliTest, AppliesParamsAndLattice) {
  std::ofstream(dir_ / "p.yaml") << "dt_s: 0.1\ntraining: {epochs: 1}\n";
  std::ofstream(dir_ / "l.yaml") << "lattice: {yaw_bins: 8}\n";
  const std::string d = dir_.string();
  ASSERT_EQ(run("transition --demos " + d + "/demo.csv --out " + d + "/m.dvpf --json " + d +
                "/j.json --params " + d + "/p.yaml --lattice " + d + "/l.yaml --epochs 2"),
            0)
      << file("stderr.txt");
  const core::DynamicsModel m = io::load_dynamics_model(dir_ / "m.dvpf");
  EXPECT_DOUBLE_EQ(m.dt_s, 0.1);
  EXPECT_EQ(m.lattice.yaw_bins, 8);
  EXPECT_NE(file("j.json").find("\"epochs\": 2"), std::string::npos);
}

// Tests the exit statuses: 2 for usage errors, 1 for a bad input file (named), 0 for --help.
TEST_F(CliTest, ReportsErrorsWithExitStatus) {
  const std::string d = dir_.string();
  EXPECT_EQ(run("transition --out x --json y"), 2);
  EXPECT_NE(file("stderr.txt").find("missing required option --demos"), std::string::npos);
  std::ofstream(dir_ / "bad.csv") << "t,x,y,z,yaw\n0,0,0,0,0\n0.1,0,nan,0,0\n";
  EXPECT_EQ(
      run("transition --demos " + d + "/bad.csv --out " + d + "/m.dvpf --json " + d + "/j.json"),
      1);
  EXPECT_NE(file("stderr.txt").find("bad.csv:3:3 (y): non-finite value 'nan'"), std::string::npos)
      << file("stderr.txt");
  EXPECT_FALSE(std::filesystem::exists(dir_ / "m.dvpf"));
  EXPECT_EQ(run("transition --help"), 0);
  EXPECT_NE(file("stdout.txt").find("usage: dvpf_learn transition"), std::string::npos);
  EXPECT_EQ(run("--help"), 0);
  EXPECT_EQ(run("nosuch"), 2);
}

// Tests that SIGINT during training exits with 130 without writing the outputs. The signal
// goes out once the program logged its first line (its handlers are installed before the
// subcommand runs), never at a fixed time that a loaded machine can beat.
TEST_F(CliTest, SigintStopsCleanly) {
  const std::string d = dir_.string();
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    std::freopen((d + "/stderr.txt").c_str(), "w", stderr);
    execl(kExe.c_str(), kExe.c_str(), "transition", "--demos", (d + "/demo.csv").c_str(), "--out",
          (d + "/m.dvpf").c_str(), "--json", (d + "/j.json").c_str(), "--epochs", "100000",
          "--log-level", "info", static_cast<char*>(nullptr));
    _exit(127);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (file_if_any("stderr.txt").find("lattice ") == std::string::npos &&
         std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (file_if_any("stderr.txt").find("lattice ") == std::string::npos) {
    kill(pid, SIGKILL);
    waitpid(pid, nullptr, 0);
    FAIL() << "no ready line within 60 s: " << file_if_any("stderr.txt");
  }
  kill(pid, SIGINT);
  const auto stop_deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  int status = 0;
  bool exited = false;
  while (!(exited = waitpid(pid, &status, WNOHANG) == pid) &&
         std::chrono::steady_clock::now() < stop_deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (!exited) {
    kill(pid, SIGKILL);
    waitpid(pid, &status, 0);
    FAIL() << "dvpf_learn did not stop within 60 s of SIGINT";
  }
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 130) << file("stderr.txt");
  EXPECT_NE(file("stderr.txt").find("interrupted by signal 2"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir_ / "m.dvpf"));
  EXPECT_FALSE(std::filesystem::exists(dir_ / "j.json"));
}

}  // namespace
}  // namespace dvpf::learner
