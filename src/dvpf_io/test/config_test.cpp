#include "dvpf/io/config.hpp"

#include <regex>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dvpf/io/io_error.hpp"
#include "dvpf/testing/temp_dir.hpp"

namespace dvpf::io {
namespace {

std::string config_error(const std::string& yaml) {
  try {
    parse_config(yaml, "cfg.yaml");
  } catch (const IoError& e) {
    return e.what();
  }
  return "";
}

// Tests that an empty document keeps every default.
TEST(ConfigTest, EmptyDocumentKeepsDefaults) {
  const DvpfConfig c = parse_config("", "cfg.yaml");
  EXPECT_EQ(c.lattice, default_lattice_spec());
  EXPECT_DOUBLE_EQ(c.dt_s, 0.0625);
  EXPECT_EQ(c.training.epochs, core::TransitionTrainOptions{}.epochs);
}

// Tests that present keys override the base and absent ones keep it (layering).
TEST(ConfigTest, OverridesOnlyPresentKeys) {
  DvpfConfig base;
  base.training.epochs = 7;
  const DvpfConfig c = parse_config(
      "lattice:\n  z: {bins: 11}\n  yaw_bins: 8\ndt_s: 0.1\ntraining:\n  optimizer: sgd\n"
      "  seed: 42\ndemonstrations: {command_sampling: step_average}\n"
      "observation: {sigma_fraction: 0.25}\n",
      "cfg.yaml", base);
  EXPECT_EQ(c.lattice.z.bins, 11);
  EXPECT_DOUBLE_EQ(c.lattice.z.max_m, 2.0);
  EXPECT_EQ(c.lattice.yaw_bins, 8);
  EXPECT_EQ(c.lattice.x.bins, default_lattice_spec().x.bins);
  EXPECT_DOUBLE_EQ(c.dt_s, 0.1);
  EXPECT_EQ(c.training.optimizer, core::TransitionTrainOptions::Optimizer::kSgd);
  EXPECT_EQ(c.training.seed, 42u);
  EXPECT_EQ(c.training.epochs, 7);
  EXPECT_EQ(c.command_sampling, CommandSampling::kStepAverage);
  EXPECT_DOUBLE_EQ(c.observation_sigma_fraction, 0.25);
}

// Tests that to_yaml round-trips through parse_config.
TEST(ConfigTest, YamlRoundTrip) {
  DvpfConfig c;
  c.lattice.x = {-1.25, 3.5, 17};
  c.dt_s = 0.1 / 3.0;
  c.training.learning_rate = 0.012345678901234;
  c.training.seed = 18446744073709551615ULL;
  c.command_sampling = CommandSampling::kStepAverage;
  const DvpfConfig r = parse_config(to_yaml(c), "rt");
  EXPECT_EQ(r.lattice, c.lattice);
  EXPECT_EQ(r.dt_s, c.dt_s);
  EXPECT_EQ(r.training.learning_rate, c.training.learning_rate);
  EXPECT_EQ(r.training.seed, c.training.seed);
  EXPECT_EQ(r.command_sampling, c.command_sampling);
}

struct BadCase {
  const char* yaml;
  const char* error_regex;
};

// Tests that unknown keys, wrong types and invalid values are rejected naming key and line.
TEST(ConfigTest, RejectsBadDocumentsNamingTheKey) {
  const std::vector<BadCase> cases = {
      {"latice: {}\n", R"(cfg\.yaml:1:1 \(latice\): unknown key 'latice')"},
      {"lattice:\n  x: {min_m: 0, max_m: 1, bin: 3}\n",
       R"(cfg\.yaml:2:\d+ \(lattice\.x\.bin\): unknown key 'bin')"},
      {"training:\n  epochs: 5\n  momentum: 0.9\n",
       R"(cfg\.yaml:3:3 \(training\.momentum\): unknown key)"},
      {"dt_s: fast\n", R"(cfg\.yaml:1:7 \(dt_s\): expected a number, got 'fast')"},
      {"dt_s: -0.1\n", R"(\(dt_s\): must be > 0)"},
      {"dt_s: .nan\n", R"(\(dt_s\): value must be finite)"},
      {"lattice:\n  yaw_bins: 2.5\n", R"(\(lattice\.yaw_bins\): expected an integer, got '2\.5')"},
      {"lattice:\n  x: {min_m: 1, max_m: 0}\n", R"(\(lattice\): invalid lattice: )"},
      {"lattice:\n  z: {bins: 1}\n", R"(\(lattice\): invalid lattice: )"},
      {"lattice: [1, 2]\n", R"(\(lattice\): expected a mapping)"},
      {"training:\n  epochs: -1\n", R"(\(training\.epochs\): must be >= 0)"},
      {"training:\n  seed: -3\n", R"(\(training\.seed\): expected a nonnegative integer)"},
      {"training:\n  min_speed_mps: -0.1\n", R"(\(training\.min_speed_mps\): must be >= 0)"},
      {"training:\n  likelihood_weight: -1\n",
       R"(\(training\.likelihood_weight\): must be finite and >= 0)"},
      {"training:\n  optimizer: rmsprop\n", R"(\(training\.optimizer\): expected adam or sgd)"},
      {"training:\n  lr_decay: 1.5\n", R"(\(training\.lr_decay\): must be in \(0, 1\])"},
      {"training:\n  epochs: [1]\n", R"(\(training\.epochs\): expected a scalar)"},
      {"demonstrations: {command_sampling: cubic}\n",
       R"(expected zero_order_hold or step_average)"},
      {"lattice: {x: {min_m: 0\n", R"(cfg\.yaml:\d+:\d+: YAML syntax error)"},
      {"- 1\n- 2\n", R"(cfg\.yaml:1:1: expected a mapping)"},
  };
  for (const BadCase& c : cases) {
    const std::string error = config_error(c.yaml);
    EXPECT_TRUE(std::regex_search(error, std::regex(c.error_regex)))
        << "yaml:\n"
        << c.yaml << "got '" << error << "', expected /" << c.error_regex << "/";
  }
}

// Tests that the installed default file parses and equals the built-in defaults.
TEST(ConfigTest, DefaultFileEqualsBuiltInDefaults) {
  const DvpfConfig c = load_config(std::string(DVPF_IO_SOURCE_DIR) + "/config/dvpf_default.yaml");
  const DvpfConfig d;
  EXPECT_EQ(to_yaml(c), to_yaml(d));
}

// Tests that a missing file is reported with its path.
TEST(ConfigTest, MissingFileNamesPath) {
  const dvpf::testing::TempDir dir("dvpf_io_test");
  EXPECT_THROW(load_config(dir.path() / "absent.yaml"), IoError);
}

}  // namespace
}  // namespace dvpf::io
