#include "dvpf/io/model_file.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <regex>
#include <string>

#include <gtest/gtest.h>

#include "dvpf/io/atomic_file.hpp"
#include "dvpf/io/io_error.hpp"
#include "dvpf/testing/temp_dir.hpp"

namespace dvpf::io {
namespace {

const std::filesystem::path kFixture =
    std::filesystem::path(DVPF_IO_SOURCE_DIR) / "test/fixtures/transition_v1.dvpf";

// The model stored in the version-1 fixture: deterministic, exactly representable logits.
core::DynamicsModel fixture_model() {
  core::DynamicsModel m;
  m.lattice.x = {-2.5, 2.5, 34};
  m.lattice.y = {-2.0, 3.0, 26};
  m.lattice.z = {0.0, 2.0, 21};
  m.lattice.yaw_bins = 16;
  m.dt_s = 0.0625;
  m.scale = {2.4, 3.2, 1.6, 6.25};
  std::array<core::Kernel, core::kNumActions> logits{};
  for (int j = 0; j < core::kNumActions; ++j) {
    for (int k = 0; k < core::kKernelTaps; ++k) {
      logits[static_cast<std::size_t>(j)][static_cast<std::size_t>(k)] =
          0.125 * ((j * 81 + k) % 17) - 1.0;
    }
  }
  m.transition = core::TransitionModel::from_logits(logits);
  return m;
}

void expect_equal(const core::DynamicsModel& a, const core::DynamicsModel& b) {
  EXPECT_EQ(a.lattice, b.lattice);
  EXPECT_EQ(a.dt_s, b.dt_s);
  EXPECT_EQ(a.scale.vx_mps, b.scale.vx_mps);
  EXPECT_EQ(a.scale.vy_mps, b.scale.vy_mps);
  EXPECT_EQ(a.scale.vz_mps, b.scale.vz_mps);
  EXPECT_EQ(a.scale.yaw_rate_radps, b.scale.yaw_rate_radps);
  EXPECT_EQ(a.transition.all_logits(), b.transition.all_logits());
  EXPECT_EQ(a.transition.kernels(), b.transition.kernels());
}

std::string error_of(const std::string& bytes) {
  try {
    decode_dynamics_model(bytes, "m.dvpf");
  } catch (const IoError& e) {
    return e.what();
  }
  return "";
}

// Tests that save -> load reproduces a random model bit for bit, via the atomic write.
TEST(ModelFileTest, RoundTripsExactly) {
  const dvpf::testing::TempDir dir("dvpf_io_test");
  core::DynamicsModel m = fixture_model();
  m.transition = core::TransitionModel::random(7, 0.8);
  const auto path = dir.path() / "model.dvpf";
  save_dynamics_model(path, m);
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "model.dvpf.tmp"));
  expect_equal(load_dynamics_model(path), m);
  // Overwriting an existing file works too.
  save_dynamics_model(path, fixture_model());
  expect_equal(load_dynamics_model(path), fixture_model());
}

// Tests that the optional speed_scaled section round-trips, is absent from the paper's
// models (so their bytes do not change).
TEST(ModelFileTest, SpeedScaledFlagRoundTrips) {
  core::DynamicsModel m = fixture_model();
  EXPECT_FALSE(decode_dynamics_model(encode_dynamics_model(m), "m.dvpf").speed_scaled);
  EXPECT_EQ(encode_dynamics_model(m).find("speed_scaled"), std::string::npos);
  m.speed_scaled = true;
  const core::DynamicsModel back = decode_dynamics_model(encode_dynamics_model(m), "m.dvpf");
  EXPECT_TRUE(back.speed_scaled);
  expect_equal(back, m);
}

// Tests that the checked-in version-1 fixture still loads (regression for format changes).
// Regenerate only for a new version: DVPF_REGENERATE_FIXTURES=1 writes it from fixture_model().
TEST(ModelFileTest, LoadsVersion1Fixture) {
  if (std::getenv("DVPF_REGENERATE_FIXTURES") != nullptr) {
    save_dynamics_model(kFixture, fixture_model());
  }
  const core::DynamicsModel m = load_dynamics_model(kFixture);
  expect_equal(m, fixture_model());
  EXPECT_EQ(read_file(kFixture), encode_dynamics_model(fixture_model()));
}

// Tests that other kinds, versions, truncation and bad contents get clear errors.
TEST(ModelFileTest, RejectsWrongOrCorruptFiles) {
  const std::string good = encode_dynamics_model(fixture_model());
  EXPECT_EQ(error_of(good), "");
  EXPECT_EQ(error_of(""), "m.dvpf: empty file");
  SectionFileWriter policy("DVPF-POLICY", 1);
  EXPECT_TRUE(std::regex_search(error_of(policy.bytes()),
                                std::regex("wrong magic: expected a DVPF-TRANSITION file, found "
                                           "'DVPF-POLICY'")));
  std::string v9 = good;
  v9[16] = 9;
  EXPECT_TRUE(std::regex_search(error_of(v9), std::regex("unsupported DVPF-TRANSITION version 9")));
  EXPECT_TRUE(
      std::regex_search(error_of(good.substr(0, good.size() / 2)), std::regex("truncated")));
  std::string flipped = good;
  flipped[good.size() - 100] ^= 0x10;
  EXPECT_TRUE(std::regex_search(error_of(flipped), std::regex("checksum mismatch in section")));

  const auto with = [](auto edit) {
    SectionFileWriter w(std::string(kTransitionMagic), kTransitionVersion);
    std::array<double, 6> bounds = {-2.5, 2.5, -2.0, 3.0, 0.0, 2.0};
    std::array<std::int64_t, 4> bins = {34, 26, 21, 16};
    std::array<double, 1> dt = {0.0625};
    std::array<double, 4> scale = {2.4, 3.2, 1.6, 6.25};
    std::vector<double> logits(8 * 81, 0.0);
    std::vector<std::uint64_t> logit_dims = {8, 81};
    edit(bounds, bins, dt, scale, logits, logit_dims);
    w.add_f64("lattice_bounds", {3, 2}, bounds);
    w.add_i64("lattice_bins", {4}, bins);
    w.add_f64("dt_s", {1}, dt);
    w.add_f64("action_scale", {4}, scale);
    w.add_f64("logits", logit_dims, logits);
    return w.bytes();
  };
  const auto expect_error = [&](const std::string& bytes, const char* regex) {
    const std::string e = error_of(bytes);
    EXPECT_TRUE(std::regex_search(e, std::regex(regex)))
        << "got '" << e << "' for /" << regex << "/";
  };
  expect_error(with([](auto&, auto&, auto&, auto&, auto&, auto&) {}), "^$");
  expect_error(with([](auto&, auto&, auto&, auto&, auto& l, auto& d) {
                 l.resize(7 * 81);
                 d = {7, 81};
               }),
               "section 'logits' has dims \\[7,81\\], expected \\[8,81\\]");
  expect_error(with([](auto&, auto&, auto&, auto&, auto& l, auto&) {
                 l[5] = std::numeric_limits<double>::infinity();
               }),
               "section 'logits' holds a non-finite value at index 5");
  expect_error(with([](auto& b, auto&, auto&, auto&, auto&, auto&) { b[0] = std::nan(""); }),
               "section 'lattice_bounds' holds a non-finite value at index 0");
  expect_error(with([](auto& b, auto&, auto&, auto&, auto&, auto&) { b[1] = -3.0; }),
               "m\\.dvpf: invalid lattice: ");
  expect_error(with([](auto&, auto& n, auto&, auto&, auto&, auto&) { n[3] = -16; }),
               "section 'lattice_bins' value -16 out of range");
  expect_error(with([](auto&, auto&, auto& dt, auto&, auto&, auto&) { dt[0] = 0.0; }),
               "section 'dt_s' must be > 0");
  expect_error(with([](auto&, auto&, auto&, auto& s, auto&, auto&) { s[2] = -1.0; }),
               "section 'action_scale': ");
  // A file of the right kind missing a section.
  SectionFileWriter partial(std::string(kTransitionMagic), kTransitionVersion);
  add_lattice_sections(partial, fixture_model().lattice);
  expect_error(partial.bytes(), "m\\.dvpf: missing section 'dt_s'");
}

// Tests that loading a missing file and saving into a missing folder name the path.
TEST(ModelFileTest, FileErrorsNameThePath) {
  const dvpf::testing::TempDir dir("dvpf_io_test");
  const auto missing = dir.path() / "none.dvpf";
  EXPECT_THROW(load_dynamics_model(missing), IoError);
  try {
    save_dynamics_model(dir.path() / "no/such/dir/m.dvpf", fixture_model());
    FAIL();
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("no/such/dir/m.dvpf"), std::string::npos);
  }
}

}  // namespace
}  // namespace dvpf::io
