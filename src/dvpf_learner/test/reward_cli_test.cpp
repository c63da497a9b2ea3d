// End-to-end: `dvpf_learn transition` -> `reward` -> `evaluate` on small synthetic CSVs, and
// the errors for mismatched or wrong files.
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <regex>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "test_util.hpp"

#include "dvpf/core/angle.hpp"
#include "dvpf/io/atomic_file.hpp"
#include "dvpf/io/policy_file.hpp"

namespace dvpf::learner {
namespace {

const std::string kExe = DVPF_LEARN_EXE;
using dvpf::core::kPi;

using testing::compact;

class RewardCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::random_device rd;
    dir_ = std::filesystem::temp_directory_path() / ("dvpf_reward_cli_" + std::to_string(rd()));
    std::filesystem::create_directories(dir_);
    d_ = dir_.string();
    // Two 1.3-lap circles at 100 Hz (radius 1.5 m, 1.2 m/s, z 0.8 m), phases 0 and pi.
    for (int f = 0; f < 2; ++f) {
      std::string name = "c";  // (not "c" + to_string: GCC 12 -Wrestrict false positive)
      name += std::to_string(f);
      name += ".csv";
      std::ofstream csv(dir_ / name);
      csv << "k,t,x,y,z,yaw\n";
      for (int k = 0; k <= 1000; ++k) {
        const double t = 0.01 * k, phi = f * kPi + 0.8 * t;
        csv << k << ',' << t << ',' << 1.5 * std::cos(phi) << ',' << 1.5 * std::sin(phi) << ",0.8,"
            << std::remainder(phi + kPi / 2.0, 2.0 * kPi) << '\n';
      }
    }
    // A small lattice so that the whole chain runs in a few seconds.
    std::ofstream(dir_ / "small.yaml")
        << "lattice:\n  x: {min_m: -2.0, max_m: 2.0, bins: 17}\n"
           "  y: {min_m: -2.0, max_m: 2.0, bins: 17}\n  z: {min_m: 0.4, max_m: 1.2, bins: 3}\n"
           "  yaw_bins: 8\ntraining: {epochs: 4}\n";
    std::ofstream(dir_ / "other.yaml") << "lattice: {yaw_bins: 12}\n";
  }
  void TearDown() override {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  int run(const std::string& args) {
    const std::string cmd = kExe + " " + args + " > " + d_ + "/stdout.txt 2> " + d_ + "/stderr.txt";
    const int status = std::system(cmd.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  std::string file(const std::string& name) { return io::read_file(dir_ / name); }
  std::string demos() const { return "--demos " + d_ + "/c0.csv " + d_ + "/c1.csv"; }
  void make_model() {
    ASSERT_EQ(run("transition " + demos() + " --params " + d_ + "/small.yaml --out " + d_ +
                  "/m.dvpf --json " + d_ + "/t.json"),
              0)
        << file("stderr.txt");
  }
  std::filesystem::path dir_;
  std::string d_;
};

// Tests the chain transition -> reward -> evaluate: progress and losses printed, a loadable
// policy file, Table 2 printed and written in the agreed JSON layout.
TEST_F(RewardCliTest, RewardThenEvaluateWritesPolicyAndTable2) {
  make_model();
  ASSERT_EQ(
      run("reward " + demos() + " --transition " + d_ + "/m.dvpf --out " + d_ + "/p.dvpf --json " +
          d_ + "/r.json --epochs 6 --gamma 0.9 --params " + d_ + "/small.yaml --log-level info"),
      0)
      << file("stderr.txt");
  const std::string err = file("stderr.txt");
  EXPECT_NE(err.find("epoch 6/12 (50%)"), std::string::npos) << err;
  EXPECT_TRUE(std::regex_search(err, std::regex("epoch 12/12 \\(100%\\).*vanilla loss [0-9]")))
      << err;
  EXPECT_NE(file("stdout.txt").find("final loss: dvpf "), std::string::npos);
  const io::PolicyBundle p = io::load_policy(dir_ / "p.dvpf");
  EXPECT_EQ(p.dynamics.lattice.x.bins, 17);
  EXPECT_EQ(p.gamma, 0.9);
  EXPECT_TRUE(
      std::regex_search(compact(file("r.json")), std::regex("\"vanilla\":\\{\"final_loss\":")));

  ASSERT_EQ(run("evaluate --policy " + d_ + "/p.dvpf " + demos() + " --json " + d_ +
                "/e.json --seeds 2 --rollouts-csv " + d_ + "/rollouts.csv"),
            0)
      << file("stderr.txt");
  const std::string out = file("stdout.txt");
  EXPECT_NE(out.find("Deep Vector Policy Fields"), std::string::npos) << out;
  std::smatch m;
  const std::string j = compact(file("e.json"));
  ASSERT_TRUE(std::regex_search(
      j, m,
      std::regex(
          "\\{\"table2\":\\{\"dvpf\":\\{\"deviation\":([0-9.e+-]+),\"max_accel\":([0-9.e+-]+)\\},"
          "\"vanilla\":\\{\"deviation\":([0-9.e+-]+),\"max_accel\":([0-9.e+-]+)\\}\\},"
          "\"rollouts\":4,")))
      << j;
  EXPECT_LT(std::stod(m[1]), std::stod(m[3])) << j;
  EXPECT_TRUE(std::regex_search(
      j, std::regex("\"coverage\":\\{\"dvpf\":[0-9.e+-]+,\"vanilla\":[0-9.e+-]+\\}")))
      << j;
  // The rollouts file: a header, then rows of both policies' rollouts and the demonstrations.
  std::istringstream csv(file("rollouts.csv"));
  std::string line;
  ASSERT_TRUE(std::getline(csv, line));
  EXPECT_EQ(line, "policy,demo,seed,t,x,y,z,yaw");
  std::map<std::string, std::size_t> rows;
  while (std::getline(csv, line)) ++rows[line.substr(0, line.find(','))];
  EXPECT_EQ(rows.size(), 3u);
  EXPECT_GT(rows["demonstration"], 0u);
  EXPECT_EQ(rows["dvpf"], rows["vanilla"]);
  EXPECT_EQ(rows["dvpf"], 2 * rows["demonstration"]);  // 2 seeds, rollouts as long as the demos
}

// Tests the mismatch and wrong-file errors: a config lattice other than the model's, a policy
// given as the transition model, a transition model given as the policy, a missing file.
TEST_F(RewardCliTest, MismatchesAndWrongFilesAreClearErrors) {
  make_model();
  const std::string reward =
      "reward " + demos() + " --out " + d_ + "/p.dvpf --json " + d_ + "/r.json --epochs 1 ";
  EXPECT_EQ(run(reward + "--transition " + d_ + "/m.dvpf --params " + d_ + "/other.yaml"), 1);
  EXPECT_TRUE(std::regex_search(file("stderr.txt"),
                                std::regex("other\\.yaml: lattice mismatch: the config's lattice "
                                           ".* differs from the transition model .*m\\.dvpf")))
      << file("stderr.txt");
  EXPECT_FALSE(std::filesystem::exists(dir_ / "p.dvpf"));
  ASSERT_EQ(run(reward + "--transition " + d_ + "/m.dvpf"), 0) << file("stderr.txt");
  EXPECT_EQ(run(reward + "--transition " + d_ + "/p.dvpf"), 1);
  EXPECT_NE(file("stderr.txt").find("expected a DVPF-TRANSITION file, found 'DVPF-POLICY'"),
            std::string::npos)
      << file("stderr.txt");
  EXPECT_EQ(run("evaluate --policy " + d_ + "/m.dvpf " + demos() + " --json " + d_ + "/e.json"), 1);
  EXPECT_NE(file("stderr.txt").find("expected a DVPF-POLICY file, found 'DVPF-TRANSITION'"),
            std::string::npos)
      << file("stderr.txt");
  EXPECT_FALSE(std::filesystem::exists(dir_ / "e.json"));
  EXPECT_EQ(run("evaluate --policy " + d_ + "/none.dvpf " + demos() + " --json " + d_ + "/e.json"),
            1);
  EXPECT_NE(file("stderr.txt").find("none.dvpf"), std::string::npos);
  EXPECT_EQ(run("evaluate --policy " + d_ + "/p.dvpf --json x"), 2);
  EXPECT_NE(file("stderr.txt").find("missing required option --demos"), std::string::npos);
  EXPECT_EQ(run("evaluate --policy " + d_ + "/p.dvpf " + demos() + " --json x --seeds 0"), 2);
  EXPECT_EQ(run(reward + "--transition " + d_ + "/m.dvpf --max-yaw-rate -1"), 2);
  EXPECT_NE(file("stderr.txt").find("--max-yaw-rate: must be finite and >= 0"), std::string::npos)
      << file("stderr.txt");
}

// Tests that the vehicle limits given on the command line reach the policy file, are reported
// (the demonstrated circle at 1.2 m/s is over a 1.0 m/s limit on every training step) and bound
// every command of the stored field.
TEST_F(RewardCliTest, VehicleLimitsReachThePolicyAndBoundItsField) {
  make_model();
  ASSERT_EQ(run("reward " + demos() + " --transition " + d_ + "/m.dvpf --out " + d_ +
                "/p.dvpf --json " + d_ + "/r.json --epochs 2 --params " + d_ +
                "/small.yaml --max-speed-xy 1.0 --max-speed-z 0.5 --max-yaw-rate 0.5 "
                "--log-level info"),
            0)
      << file("stderr.txt");
  EXPECT_TRUE(std::regex_search(
      file("stderr.txt"), std::regex("vehicle limits: ([0-9]+) of \\1 training steps over them")))
      << file("stderr.txt");
  const io::PolicyBundle p = io::load_policy(dir_ / "p.dvpf");
  const core::VehicleLimits expected{1.0, 0.5, 0.5, 0.0};
  EXPECT_EQ(p.options.limits, expected);
  core::VectorPolicyField field = p.field(core::PolicyKind::kDvpf);
  const core::Lattice lattice(p.dynamics.lattice);
  for (std::size_t c = 0; c < lattice.size(); ++c) {
    ASSERT_FALSE(core::exceeds_limits(field.command(lattice.point(c)), expected)) << "cell " << c;
  }
  EXPECT_TRUE(std::regex_search(compact(file("r.json")),
                                std::regex("\"vehicle_limits\":\\{\"max_speed_xy_mps\":1,")))
      << file("r.json");
}

}  // namespace
}  // namespace dvpf::learner
