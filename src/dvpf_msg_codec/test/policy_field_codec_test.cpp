#include "dvpf/msg_codec/policy_field_codec.hpp"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "dvpf/core/action_basis.hpp"
#include "dvpf/core/lattice.hpp"
#include "dvpf/testing/fixtures.hpp"

namespace dvpf::msg_codec {
namespace {

// 9 x 9 x 5 x 4, 0.5 m cells.
core::LatticeSpec small_spec() { return dvpf::testing::small_lattice_spec(); }

// Tests that Q and the speed model survive encode -> decode (cell-major <-> action-major).
TEST(PolicyFieldCodecTest, RoundTripsQAndSpeedModel) {
  const core::Lattice l(small_spec());
  std::vector<float> q(l.size() * core::kNumActions);
  for (std::size_t i = 0; i < q.size(); ++i) q[i] = static_cast<float>(i % 97) * 0.25F;
  std::vector<double> w(l.size()), ws(l.size());
  for (std::size_t s = 0; s < l.size(); ++s) {
    w[s] = static_cast<double>(s % 5);
    ws[s] = 0.5 * static_cast<double>(s % 5);
  }
  const core::SpeedModel speed = core::SpeedModel::from_parts(l, w, ws, 0.5, 1.0);
  const msg::PolicyField m = encode_policy_field(l, q, &speed, 3);
  EXPECT_EQ(m.values_per_cell, kValuesPerCellWithSpeed);
  EXPECT_EQ(m.values.size(), l.size() * 10);
  // Cell-major: values[s * 10 + a] == q[a * cells + s].
  EXPECT_FLOAT_EQ(m.values[7 * 10 + 2], q[2 * l.size() + 7]);
  const DecodedPolicyField d = decode_policy_field(m);
  EXPECT_EQ(d.q, q);
  EXPECT_EQ(d.version, 3U);
  ASSERT_TRUE(d.has_speed_model());
  for (std::size_t s = 0; s < l.size(); ++s) {
    EXPECT_DOUBLE_EQ(d.speed_weight[s], w[s]);
    EXPECT_DOUBLE_EQ(d.speed_weighted[s], ws[s]);
  }
  const msg::PolicyField q_only = encode_policy_field(l, q, nullptr, 4);
  EXPECT_EQ(q_only.values_per_cell, kValuesPerCellQOnly);
  EXPECT_FALSE(decode_policy_field(q_only).has_speed_model());
}

// Tests that the run-time parameters travel with the field, and that bad ones are refused.
TEST(PolicyFieldCodecTest, CarriesTheRunTimeParameters) {
  const core::Lattice l(small_spec());
  const std::vector<float> q(l.size() * core::kNumActions, 1.0F);
  EXPECT_FALSE(decode_policy_field(encode_policy_field(l, q, nullptr, 1)).parameters.has_scale());
  FieldParameters fp;
  fp.dt_s = 0.05;
  fp.temperature = 0.7;
  fp.speed_prior_weight = 2.0;
  fp.scale = {1.5, 1.6, 0.9, 4.0};
  const msg::PolicyField m = encode_policy_field(l, q, nullptr, 2, {}, fp);
  const FieldParameters d = decode_policy_field(m).parameters;
  EXPECT_EQ(d.dt_s, 0.05);
  EXPECT_EQ(d.temperature, 0.7);
  EXPECT_EQ(d.speed_prior_weight, 2.0);
  ASSERT_TRUE(d.has_scale());
  EXPECT_EQ(d.scale.vz_mps, 0.9);
  EXPECT_EQ(d.scale.yaw_rate_radps, 4.0);
  msg::PolicyField bad = m;
  bad.dt_s = -0.1;
  try {
    decode_policy_field(bad);
    FAIL() << "no exception";
  } catch (const ConversionError& e) {
    EXPECT_NE(std::string(e.what()).find("PolicyField.dt_s"), std::string::npos) << e.what();
  }
  bad = m;
  bad.action_scale[2] = 0.0;  // partial scale
  EXPECT_THROW(decode_policy_field(bad), ConversionError);
  bad = m;
  bad.temperature = std::numeric_limits<double>::infinity();
  EXPECT_THROW(decode_policy_field(bad), ConversionError);
}

// Tests that fields outside the agreed layout are refused with the problem named.
TEST(PolicyFieldCodecTest, RejectsFieldsOutsideTheLayout) {
  const core::Lattice l(small_spec());
  const std::vector<float> q(l.size() * core::kNumActions, 1.0F);
  msg::PolicyField m = encode_policy_field(l, q, nullptr, 1);
  msg::PolicyField bad = m;
  bad.values_per_cell = 1;
  bad.values.resize(l.size());
  EXPECT_THROW(decode_policy_field(bad), ConversionError);
  bad = m;
  bad.values.pop_back();
  EXPECT_THROW(decode_policy_field(bad), ConversionError);
  bad = m;
  bad.values[5] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(decode_policy_field(bad), ConversionError);
  EXPECT_THROW(encode_policy_field(l, std::vector<float>(3), nullptr, 1), ConversionError);
}

}  // namespace
}  // namespace dvpf::msg_codec
