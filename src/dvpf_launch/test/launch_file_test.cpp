// Tests of launch file parsing and executable resolution.
#include "dvpf/launch/launch_file.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dvpf/testing/temp_dir.hpp"

namespace dvpf::launch {
namespace {

namespace fs = std::filesystem;

// Tests that every key of the format is read, with defaults for the absent ones.
TEST(LaunchFileTest, ReadsEveryKey) {
  const LaunchFile f = parse_launch_file(R"(
name: demo
dds: fastdds
domain_id: 12
stop_timeout_s: 2.5
env: {A: "1"}
nodes:
  - name: vl
    executable: dvpf_vehicle_link
    package: dvpf_vehicle_link
    args: [--log-level, debug]
    params: cfg/vl.yaml
    env: {B: two}
    dds: cyclonedds
    domain_id: 3
    respawn: true
    respawn_limit: 7
    respawn_delay_s: 0.25
  - name: tool
    executable: ./tool.sh
    oneshot: true
)",
                                         "demo.yaml", "/base");
  EXPECT_EQ(f.name, "demo");
  EXPECT_EQ(f.dds, "fastdds");
  EXPECT_EQ(f.domain_id, 12);
  EXPECT_DOUBLE_EQ(f.stop_timeout_s, 2.5);
  EXPECT_EQ(f.env.at("A"), "1");
  ASSERT_EQ(f.nodes.size(), 2U);
  const NodeSpec& a = f.nodes[0];
  EXPECT_EQ(a.name, "vl");
  EXPECT_EQ(a.executable, "dvpf_vehicle_link");
  EXPECT_EQ(a.package, "dvpf_vehicle_link");
  EXPECT_EQ(a.args, (std::vector<std::string>{"--log-level", "debug"}));
  EXPECT_EQ(a.params, fs::path("/base/cfg/vl.yaml"));
  EXPECT_EQ(a.env.at("B"), "two");
  EXPECT_EQ(a.dds, "cyclonedds");
  EXPECT_EQ(a.domain_id, 3);
  EXPECT_TRUE(a.respawn);
  EXPECT_EQ(a.respawn_limit, 7);
  EXPECT_DOUBLE_EQ(a.respawn_delay_s, 0.25);
  const NodeSpec& b = f.nodes[1];
  EXPECT_TRUE(b.oneshot);
  EXPECT_FALSE(b.respawn);
  EXPECT_EQ(b.respawn_limit, 3);
  EXPECT_TRUE(b.params.empty());
  EXPECT_FALSE(b.dds.has_value());
}

struct BadCase {
  const char* yaml;
  const char* error_regex;
};

// Tests that mistakes name the file, the key path and the value.
TEST(LaunchFileTest, RejectsMistakesNamingTheKey) {
  const std::vector<BadCase> cases = {
      {"nodes: []", "^f.yaml: nodes: expected a non-empty list"},
      {"name: x", "^f.yaml: nodes: missing"},
      {"nodez: []", "^f.yaml: nodez: unknown key"},
      {"nodes: [{executable: a}]", "nodes\\[0\\].name: missing"},
      {"nodes: [{name: a}]", "nodes\\[0\\].executable: missing"},
      {"nodes: [{name: a b, executable: x}]", "nodes\\[0\\].name: 'a b' is not"},
      {"nodes: [{name: a, executable: x}, {name: a, executable: y}]",
       "nodes\\[1\\].name: 'a' is used twice"},
      {"nodes: [{name: a, executable: x, respawn: maybe}]",
       "nodes\\[0\\].respawn: expected true or false, got 'maybe'"},
      {"nodes: [{name: a, executable: x, respawn_limit: -1}]",
       "nodes\\[0\\].respawn_limit: must be >= 0"},
      {"nodes: [{name: a, executable: x, args: a}]", "nodes\\[0\\].args: expected a list"},
      {"nodes: [{name: a, executable: x, colour: red}]", "nodes\\[0\\].colour: unknown key"},
      {"nodes: [{name: a, executable: x, dds: opendds}]",
       "nodes\\[0\\].dds: 'opendds' is not one of"},
      {"domain_id: 500\nnodes: [{name: a, executable: x}]", "domain_id: 500 is not in"},
      {"stop_timeout_s: -1\nnodes: [{name: a, executable: x}]", "stop_timeout_s: must be in"},
      {"env: {1A: x}\nnodes: [{name: a, executable: x}]", "env.1A: not a valid variable name"},
      {"nodes: [", "^f.yaml: YAML syntax error"},
  };
  for (const BadCase& c : cases) {
    SCOPED_TRACE(c.yaml);
    try {
      parse_launch_file(c.yaml, "f.yaml", "/");
      ADD_FAILURE() << "no exception";
    } catch (const LaunchError& e) {
      EXPECT_TRUE(std::regex_search(e.what(), std::regex(c.error_regex))) << e.what();
    }
  }
}

class ResolveTest : public ::testing::Test {
 protected:
  ResolveTest() {
    fs::create_directories(dir_ / "path");
    fs::create_directories(dir_ / "install" / "dvpf_thing" / "bin");
    fs::create_directories(dir_ / "launch");
    make_exe(dir_ / "path" / "on_path");
    make_exe(dir_ / "install" / "dvpf_thing" / "bin" / "in_prefix");
    make_exe(dir_ / "launch" / "local.sh");
    std::ofstream(dir_ / "path" / "not_exec") << "x";
    file_.source = dir_ / "launch" / "l.yaml";
    file_.base_dir = dir_ / "launch";
    search_.path_dirs = {dir_ / "path"};
    search_.prefixes = {dir_ / "install"};
  }
  static void make_exe(const fs::path& p) {
    std::ofstream(p) << "#!/bin/sh\n";
    chmod(p.c_str(), 0755);
  }
  NodeSpec node(const std::string& exe, const std::string& package = "") const {
    NodeSpec n;
    n.name = "n";
    n.executable = exe;
    n.package = package;
    return n;
  }
  dvpf::testing::TempDir tmp_{"dvpf_launch_resolve"};
  const fs::path dir_ = tmp_.path();
  LaunchFile file_;
  SearchPath search_;
};

// Tests that names are found on PATH, then in an isolated install prefix.
TEST_F(ResolveTest, FindsNamesOnPathThenInInstallPrefixes) {
  EXPECT_EQ(resolve_executable(node("on_path"), file_, search_), dir_ / "path" / "on_path");
  EXPECT_EQ(resolve_executable(node("in_prefix"), file_, search_),
            dir_ / "install" / "dvpf_thing" / "bin" / "in_prefix");
  EXPECT_EQ(resolve_executable(node("./local.sh"), file_, search_), dir_ / "launch" / "local.sh");
}

// Tests that a missing or non-executable file is an error naming node, package and folders.
TEST_F(ResolveTest, ExplainsMissingExecutables) {
  try {
    resolve_executable(node("dvpf_planner", "dvpf_planner"), file_, search_);
    ADD_FAILURE() << "no exception";
  } catch (const LaunchError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("node 'n': executable 'dvpf_planner' not found"), std::string::npos) << m;
    EXPECT_NE(m.find((dir_ / "install").string()), std::string::npos) << m;
    EXPECT_NE(m.find("colcon build --packages-up-to dvpf_planner"), std::string::npos) << m;
  }
  EXPECT_THROW(resolve_executable(node("not_exec"), file_, search_), LaunchError);
  EXPECT_THROW(resolve_executable(node("./missing.sh"), file_, search_), LaunchError);
}

// Tests that the shipped single-host launch file parses and names the four node executables.
TEST(ShippedLaunchFileTest, SimSingleHostParses) {
  const fs::path path = fs::path(DVPF_LAUNCH_REPO_DIR) / "launch" / "sim_single_host.yaml";
  const LaunchFile f = load_launch_file(path);
  std::vector<std::string> exes;
  for (const NodeSpec& n : f.nodes) {
    exes.push_back(n.executable);
    EXPECT_FALSE(n.package.empty()) << n.name;
    if (!n.params.empty()) {
      EXPECT_TRUE(fs::exists(n.params)) << n.params;
    }
  }
  EXPECT_EQ(exes, (std::vector<std::string>{"dvpf_vehicle_link", "dvpf_belief_tracker",
                                            "dvpf_planner", "dvpf_learner_service"}));
}

}  // namespace
}  // namespace dvpf::launch
