// Tests of dataset generation: determinism by seed, manifest, CSV format, no collisions.
#include "dvpf/sim/dataset.hpp"

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "dvpf/sim/demonstration.hpp"
#include "dvpf/sim/error.hpp"
#include "dvpf/sim/world_io.hpp"
#include "dvpf/testing/temp_dir.hpp"

namespace dvpf::sim {
namespace {

namespace fs = std::filesystem;

std::map<std::string, std::string> read_tree(const fs::path& root) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    if (!e.is_regular_file()) continue;
    std::ifstream in(e.path(), std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    files[fs::relative(e.path(), root).string()] = ss.str();
  }
  return files;
}

class DatasetTest : public ::testing::Test {
 protected:
  dvpf::testing::TempDir tmp_{"dvpf_sim_dataset_test"};
  const fs::path root_ = tmp_ / "run";
};

// Tests that the same seed gives byte-identical small datasets and another seed differs.
TEST_F(DatasetTest, SameSeedGivesByteIdenticalFiles) {
  DatasetOptions o;
  o.seed = 42;
  o.small = true;
  generate_dataset(o, root_ / "a");
  generate_dataset(o, root_ / "b");
  o.seed = 43;
  generate_dataset(o, root_ / "c");
  const auto a = read_tree(root_ / "a");
  const auto b = read_tree(root_ / "b");
  const auto c = read_tree(root_ / "c");
  ASSERT_EQ(a.size(), 11u) << "5 CSV + 5 worlds + manifest";
  EXPECT_EQ(a, b);
  EXPECT_NE(a.at("demos/goal_000.csv"), c.at("demos/goal_000.csv"));
}

// Tests that the manifest lists every file with its kind, seed, world and flags, and that
// every listed demonstration parses, has the learner's header and never collided.
TEST_F(DatasetTest, ManifestDescribesEveryFile) {
  DatasetOptions o;
  o.seed = 7;
  o.small = true;
  int progress_calls = 0;
  DatasetCallbacks cb;
  cb.progress = [&](int done, int total, const std::string&) {
    ++progress_calls;
    EXPECT_LE(done, total);
  };
  const DatasetSummary s = generate_dataset(o, root_, cb);
  EXPECT_EQ(progress_calls, 5);
  const YAML::Node m = YAML::LoadFile((root_ / "manifest.yaml").string());
  EXPECT_EQ(m["seed"].as<int>(), 7);
  ASSERT_EQ(m["files"].size(), 5u);
  int circles = 0, with_fans = 0, noisy = 0;
  for (const auto& f : m["files"]) {
    const std::string file = f["file"].as<std::string>();
    const std::string kind = f["kind"].as<std::string>();
    SCOPED_TRACE(file);
    EXPECT_TRUE(fs::exists(root_ / file));
    EXPECT_NO_THROW(load_world(root_ / f["world"].as<std::string>()));
    const auto rows = load_demonstration_csv(root_ / file);
    EXPECT_EQ(rows.size(), f["steps"].as<std::size_t>());
    std::ifstream in(root_ / file);
    std::string header;
    std::getline(in, header);
    EXPECT_EQ(header, "t,x,y,z,yaw,vx,vy,vz,yaw_rate");
    for (const auto& r : rows) {
      ASSERT_GE(r.yaw_rad, -3.1415927);
      ASSERT_LT(r.yaw_rad, 3.1415927);
      ASSERT_LE(r.command.v_W_mps.norm(), 2.0 + 1e-6);
    }
    if (kind.rfind("circle", 0) == 0) ++circles;
    if (f["fans"].as<bool>()) ++with_fans;
    if (f["control_noise"].as<bool>()) ++noisy;
    if (kind == "goal_directed") {
      EXPECT_GE(rows.size(), 300u);
      EXPECT_LE(rows.size(), 1200u);
    }
  }
  EXPECT_EQ(circles, 2);
  EXPECT_EQ(with_fans, 1);
  EXPECT_EQ(noisy, 1);
  for (const auto& e : s.entries) EXPECT_GT(e.min_clearance_m, 0.0) << e.file;
}

// Tests that a raised stop flag cancels generation without a manifest.
TEST_F(DatasetTest, StopFlagCancels) {
  std::atomic<bool> stop{true};
  DatasetCallbacks cb;
  cb.stop = &stop;
  DatasetOptions o;
  o.small = true;
  const DatasetSummary s = generate_dataset(o, root_, cb);
  EXPECT_TRUE(s.cancelled);
  EXPECT_FALSE(fs::exists(root_ / "manifest.yaml"));
}

// Tests that inconsistent options are rejected.
TEST_F(DatasetTest, RejectsBadOptions) {
  DatasetOptions o;
  o.goal_demos = -1;
  EXPECT_THROW(generate_dataset(o, root_), SimError);
  o = DatasetOptions{};
  o.min_goal_steps = 2000;
  EXPECT_THROW(generate_dataset(o, root_), SimError);
}

}  // namespace
}  // namespace dvpf::sim
