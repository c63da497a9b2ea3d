#include "dvpf/io/policy_file.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <regex>
#include <string>

#include <gtest/gtest.h>

#include "dvpf/io/atomic_file.hpp"
#include "dvpf/io/io_error.hpp"
#include "dvpf/io/model_file.hpp"
#include "dvpf/testing/temp_dir.hpp"

namespace dvpf::io {
namespace {

const std::filesystem::path kFixture =
    std::filesystem::path(DVPF_IO_SOURCE_DIR) / "test/fixtures/policy_v1.dvpf";

// The policy stored in the version-1 fixture: a small lattice (4x3x2x3 = 72 cells) and
// deterministic, exactly representable values.
PolicyBundle fixture_policy() {
  PolicyBundle b;
  b.dynamics.lattice.x = {-1.0, 1.0, 4};
  b.dynamics.lattice.y = {-1.0, 0.5, 3};
  b.dynamics.lattice.z = {0.0, 1.0, 2};
  b.dynamics.lattice.yaw_bins = 3;
  b.dynamics.dt_s = 0.0625;
  b.dynamics.scale = {10.5, 12.0, 16.0, 33.5};
  std::array<core::Kernel, core::kNumActions> logits{};
  for (std::size_t j = 0; j < core::kNumActions; ++j) {
    for (std::size_t k = 0; k < core::kKernelTaps; ++k) {
      logits[j][k] = 0.25 * static_cast<double>((j * 81 + k) % 13) - 1.5;
    }
  }
  b.dynamics.transition = core::TransitionModel::from_logits(logits);
  b.gamma = 0.9;
  b.options.temperature = 0.5;
  b.options.min_direction_l1 = 0.001;
  b.options.normalise_direction = true;
  b.options.vanilla_scaled_speed = 1.0;
  b.options.vanilla_nearest_cell = true;
  const std::size_t n = 72;
  b.speed.prior_weight = 1.0;
  b.speed.global_mean = 0.75;
  for (std::size_t i = 0; i < n; ++i) {
    b.speed.weight.push_back(0.5 * static_cast<double>(i % 5));
    b.speed.weighted_speed.push_back(0.25 * static_cast<double>(i % 7));
  }
  int v = 0;
  for (PolicyTables* t : {&b.dvpf, &b.vanilla}) {
    for (std::size_t i = 0; i < 8 * n; ++i) {
      t->reward.push_back(0.125f * static_cast<float>((v + static_cast<int>(i)) % 11) - 0.5f);
      t->q.push_back(0.25f * static_cast<float>((v + static_cast<int>(i)) % 9));
    }
    for (std::size_t i = 0; i < n; ++i) t->value.push_back(2.0f + static_cast<float>(i % 4));
    v += 3;
  }
  return b;
}

void expect_equal(const PolicyBundle& a, const PolicyBundle& b) {
  EXPECT_EQ(a.dynamics.lattice, b.dynamics.lattice);
  EXPECT_EQ(a.dynamics.dt_s, b.dynamics.dt_s);
  EXPECT_EQ(a.dynamics.scale.vx_mps, b.dynamics.scale.vx_mps);
  EXPECT_EQ(a.dynamics.scale.yaw_rate_radps, b.dynamics.scale.yaw_rate_radps);
  EXPECT_EQ(a.dynamics.transition.all_logits(), b.dynamics.transition.all_logits());
  EXPECT_EQ(a.gamma, b.gamma);
  EXPECT_EQ(a.options.temperature, b.options.temperature);
  EXPECT_EQ(a.options.min_direction_l1, b.options.min_direction_l1);
  EXPECT_EQ(a.options.normalise_direction, b.options.normalise_direction);
  EXPECT_EQ(a.options.vanilla_scaled_speed, b.options.vanilla_scaled_speed);
  EXPECT_EQ(a.options.vanilla_nearest_cell, b.options.vanilla_nearest_cell);
  EXPECT_EQ(a.options.limits, b.options.limits);
  EXPECT_EQ(a.speed.weight, b.speed.weight);
  EXPECT_EQ(a.speed.weighted_speed, b.speed.weighted_speed);
  EXPECT_EQ(a.speed.global_mean, b.speed.global_mean);
  EXPECT_EQ(a.speed.prior_weight, b.speed.prior_weight);
  for (auto kind : {core::PolicyKind::kDvpf, core::PolicyKind::kVanilla}) {
    EXPECT_EQ(a.tables(kind).reward, b.tables(kind).reward);
    EXPECT_EQ(a.tables(kind).q, b.tables(kind).q);
    EXPECT_EQ(a.tables(kind).value, b.tables(kind).value);
  }
}

std::string error_of(const std::string& bytes) {
  try {
    decode_policy(bytes, "p.dvpf");
  } catch (const IoError& e) {
    return e.what();
  }
  return "";
}

void expect_error(const std::string& bytes, const char* regex) {
  const std::string e = error_of(bytes);
  EXPECT_TRUE(std::regex_search(e, std::regex(regex))) << "got '" << e << "' for /" << regex << "/";
}

// Re-encodes the fixture with one section replaced (or removed when `drop`; added at the end
// when the fixture has no such section).
std::string with_section(const std::string& name, DType dtype, std::vector<std::uint64_t> dims,
                         std::vector<double> values, bool drop = false) {
  static constexpr std::array<std::uint32_t, 1> kV = {kPolicyVersion};
  const SectionFile f =
      SectionFile::parse(encode_policy(fixture_policy()), "fixture", kPolicyMagic, kV);
  SectionFileWriter w(std::string(kPolicyMagic), kPolicyVersion);
  const auto add_replacement = [&] {
    if (dtype == DType::kF32) {
      std::vector<float> v(values.begin(), values.end());
      w.add_f32(name, dims, v);
    } else if (dtype == DType::kI64) {
      std::vector<std::int64_t> v(values.begin(), values.end());
      w.add_i64(name, dims, v);
    } else {
      w.add_f64(name, dims, values);
    }
  };
  bool replaced = false;
  for (const Section& s : f.sections()) {
    if (s.name == name) {
      replaced = true;
      if (!drop) add_replacement();
      continue;
    }
    if (s.dtype == DType::kF64) w.add_f64(s.name, s.dims, s.f64);
    if (s.dtype == DType::kF32) w.add_f32(s.name, s.dims, s.f32);
    if (s.dtype == DType::kI64) w.add_i64(s.name, s.dims, s.i64);
  }
  if (!replaced && !drop) add_replacement();
  return w.bytes();
}

// Tests that save -> load reproduces a policy bit for bit.
TEST(PolicyFileTest, RoundTripsExactly) {
  const dvpf::testing::TempDir dir("dvpf_io_test");
  PolicyBundle b = fixture_policy();
  b.dynamics.transition = core::TransitionModel::random(3, 0.7);
  b.dvpf.q[5] = -1.0e-7f;
  b.options.normalise_direction = false;
  const auto path = dir.path() / "policy.dvpf";
  save_policy(path, b);
  expect_equal(load_policy(path), b);
  // With vehicle limits (an optional section; without them the file is byte-identical to a
  // file of the version-1 fixture's writer, see LoadsVersion1Fixture).
  b.options.limits = {1.5, 0.75, 2.0, 4.0};
  save_policy(path, b);
  const PolicyBundle limited = load_policy(path);
  expect_equal(limited, b);
  EXPECT_EQ(limited.field(core::PolicyKind::kDvpf).options().limits, b.options.limits);
}

// Tests that the checked-in version-1 fixture still loads (regression for format changes).
// Regenerate only for a new version: DVPF_REGENERATE_FIXTURES=1 writes it from fixture_policy().
TEST(PolicyFileTest, LoadsVersion1Fixture) {
  if (std::getenv("DVPF_REGENERATE_FIXTURES") != nullptr) {
    save_policy(kFixture, fixture_policy());
  }
  const PolicyBundle b = load_policy(kFixture);
  expect_equal(b, fixture_policy());
  EXPECT_EQ(read_file(kFixture), encode_policy(fixture_policy()));
  // The bundle is self-contained: both fields can be built from it.
  EXPECT_EQ(b.field(core::PolicyKind::kDvpf).kind(), core::PolicyKind::kDvpf);
  EXPECT_EQ(b.field(core::PolicyKind::kVanilla).q().size(), 8u * 72u);
}

// Tests that another file kind, a lattice mismatch and corrupt contents get clear errors.
TEST(PolicyFileTest, RejectsWrongOrCorruptFiles) {
  const std::string good = encode_policy(fixture_policy());
  EXPECT_EQ(error_of(good), "");
  EXPECT_EQ(error_of(""), "p.dvpf: empty file");
  core::DynamicsModel m = fixture_policy().dynamics;
  expect_error(encode_dynamics_model(m),
               "wrong magic: expected a DVPF-POLICY file, found 'DVPF-TRANSITION'");
  std::string v2 = good;
  v2[16] = 2;
  expect_error(v2, "unsupported DVPF-POLICY version 2");
  expect_error(good.substr(0, good.size() - 30), "truncated");
  std::string flipped = good;
  flipped[good.size() - 40] ^= 0x10;
  expect_error(flipped, "checksum mismatch in section");

  // Tables learned on another lattice (here 4x3x2x3 bins but Q sized for 60 cells).
  expect_error(with_section("dvpf_Q", DType::kF32, {8, 60}, std::vector<double>(480, 0.0)),
               "p\\.dvpf: section 'dvpf_Q' has 480 values but the policy's lattice 4x3x2x3 "
               "\\(72 cells\\) needs 576: the tables were learned on another lattice");
  expect_error(with_section("speed_weight", DType::kF64, {10}, std::vector<double>(10, 0.0)),
               "section 'speed_weight' has 10 values but the policy's lattice 4x3x2x3 has 72");
  expect_error(with_section("lattice_bins", DType::kI64, {4}, {4, 3, 2, 4}),
               "section 'dvpf_R' has 576 values but the policy's lattice 4x3x2x4 \\(96 cells\\)");
  std::vector<double> nan_q(576, 0.0);
  nan_q[7] = std::numeric_limits<double>::quiet_NaN();
  expect_error(with_section("vanilla_Q", DType::kF32, {8, 72}, nan_q),
               "section 'vanilla_Q' holds a non-finite value at index 7");
  expect_error(with_section("dvpf_V", DType::kF64, {72}, std::vector<double>(72, 0.0)),
               "section 'dvpf_V'.*dtype");
  expect_error(with_section("gamma", DType::kF64, {1}, {1.0}), "gamma 1\\.0+ outside \\[0, 1\\)");
  expect_error(with_section("policy_options", DType::kF64, {5}, {0.0, 0.0, 1.0, 1.0, 1.0}),
               "temperature must be finite and > 0");
  expect_error(with_section("policy_options", DType::kF64, {5}, {1.0, 0.0, 0.5, 1.0, 1.0}),
               "normalise_direction must be 0 or 1");
  std::vector<double> negative(72, 1.0);
  negative[3] = -1.0;
  expect_error(with_section("speed_weight", DType::kF64, {72}, negative), "speed model: ");
  expect_error(with_section("dt_s", DType::kF64, {1}, {-0.1}), "section 'dt_s' must be > 0");
  expect_error(with_section("logits", DType::kF64, {0}, {}, true), "missing section 'logits'");
  expect_error(with_section("vanilla_V", DType::kF32, {0}, {}, true),
               "missing section 'vanilla_V'");
  EXPECT_EQ(error_of(with_section("vehicle_limits", DType::kF64, {4}, {1.0, 1.0, 2.0, 0.0})), "");
  expect_error(with_section("vehicle_limits", DType::kF64, {4}, {1.0, -1.0, 2.0, 0.0}),
               "section 'vehicle_limits': .*max_speed_z_mps");
  expect_error(with_section("vehicle_limits", DType::kF64, {3}, {1.0, 1.0, 2.0}),
               "section 'vehicle_limits'");
}

// Tests that a bundle whose tables do not fit its lattice is refused before writing.
TEST(PolicyFileTest, EncodeRejectsInconsistentBundles) {
  const dvpf::testing::TempDir dir("dvpf_io_test");
  PolicyBundle b = fixture_policy();
  b.vanilla.value.pop_back();
  EXPECT_THROW(encode_policy(b), std::invalid_argument);
  EXPECT_THROW(save_policy(dir.path() / "p.dvpf", b), std::invalid_argument);
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "p.dvpf"));
  b = fixture_policy();
  b.dvpf.q[0] = std::numeric_limits<float>::infinity();
  EXPECT_THROW(encode_policy(b), std::invalid_argument);
  b = fixture_policy();
  b.options.limits.max_speed_xy_mps = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(encode_policy(b), std::invalid_argument);
  EXPECT_THROW(load_policy(dir.path() / "missing.dvpf"), IoError);
}

}  // namespace
}  // namespace dvpf::io
