#include "dvpf/msg_codec/provenance.hpp"

#include <gtest/gtest.h>

#include "dvpf/core/action_basis.hpp"
#include "dvpf/msg/cdr.hpp"
#include "dvpf/msg_codec/conversions.hpp"
#include "dvpf/msg_codec/policy_field_codec.hpp"
#include "dvpf/testing/expect_throw.hpp"
#include "dvpf/testing/fixtures.hpp"

namespace dvpf::msg_codec {
namespace {

msg::Provenance sample_provenance() {
  msg::Provenance p;
  p.learner_version = "0.1.0+3e3fca4";
  p.created_ns = 1766660000123456789;
  p.host = "ground";
  p.job = "learn reward";
  p.request = {"ground/42/1", 7};
  p.demonstrations = {{"circle_1.csv", 400, "fnv1a64:0123456789abcdef"},
                      {"flight bag", 1234, "fnv1a64:fedcba9876543210"}};
  return p;
}

// Tests FNV-1a 64 against the published test vectors and the digest's form.
TEST(ProvenanceTest, Fnv1a64MatchesTheReferenceVectors) {
  EXPECT_EQ(fnv1a64(""), 0xcbf29ce484222325ULL);
  EXPECT_EQ(fnv1a64("a"), 0xaf63dc4c8601ec8cULL);
  EXPECT_EQ(fnv1a64("foobar"), 0x85944171f73967e8ULL);
  // Incremental = at once.
  EXPECT_EQ(fnv1a64("bar", fnv1a64("foo")), fnv1a64("foobar"));
  EXPECT_EQ(fnv1a64_digest(0x85944171f73967e8ULL), "fnv1a64:85944171f73967e8");
  EXPECT_EQ(fnv1a64_digest(1), "fnv1a64:0000000000000001");
}

// Tests that the text form keeps every field, and that bad lines are refused with the line.
TEST(ProvenanceTest, TextFormRoundTripsAndRefusesBadLines) {
  const msg::Provenance p = sample_provenance();
  EXPECT_EQ(provenance_from_text(provenance_to_text(p), "t"), p);
  EXPECT_EQ(provenance_from_text(provenance_to_text({}), "t"), msg::Provenance{});
  msg::Provenance odd = p;
  odd.host = "a\tb\nc";
  EXPECT_EQ(provenance_from_text(provenance_to_text(odd), "t").host, "a b c");
  EXPECT_THROW_MATCHING(provenance_from_text("colour: red\n", "f.txt"), ConversionError,
                        "f.txt: provenance line 1 ('colour: red'): unknown key 'colour'");
  EXPECT_THROW_MATCHING(provenance_from_text("host: h\ncreated_ns: soon\n", "f.txt"),
                        ConversionError, "line 2 ('created_ns: soon'): not an integer");
  EXPECT_THROW_MATCHING(provenance_from_text("demonstration: 12 fnv\n", "f.txt"), ConversionError,
                        "steps");
  const std::string d = describe(p);
  EXPECT_NE(d.find("learner 0.1.0+3e3fca4, learn reward for ground/42/1#7 on ground"),
            std::string::npos)
      << d;
  EXPECT_NE(d.find("circle_1.csv (400 steps, fnv1a64:0123456789abcdef)"), std::string::npos) << d;
}

// Tests that a policy field's limits and provenance survive encode -> wire (CDR) -> decode,
// and that bad limits are refused naming the limit.
TEST(ProvenanceTest, PolicyFieldCarriesLimitsAndProvenanceOverTheWire) {
  const core::Lattice l(dvpf::testing::small_lattice_spec());
  const std::vector<float> q(l.size() * core::kNumActions, 0.5F);
  FieldParameters fp;
  fp.limits = {1.5, 0.5, 1.0, 2.0};
  const msg::PolicyField m = encode_policy_field(l, q, nullptr, 9, {}, fp, sample_provenance());
  EXPECT_EQ(m.limits.max_speed_xy_mps, 1.5);
  EXPECT_EQ(m.limits.max_accel_mps2, 2.0);
  const msg::PolicyField wire = msg::cdr::decode<msg::PolicyField>(msg::cdr::encode(m));
  EXPECT_EQ(wire, m);
  const DecodedPolicyField d = decode_policy_field(wire);
  EXPECT_EQ(d.parameters.limits, fp.limits);
  EXPECT_EQ(d.provenance, sample_provenance());
  msg::PolicyField bad = m;
  bad.limits.max_speed_z_mps = -1.0;
  EXPECT_THROW_MATCHING(decode_policy_field(bad), ConversionError, "max_speed_z_mps");

  core::DynamicsModel model;
  model.lattice = l.spec();
  model.dt_s = 0.0625;
  model.scale = core::ActionScale::from_lattice(l, model.dt_s);
  const msg::TransitionModel tm = to_msg(model, 2, sample_provenance());
  EXPECT_EQ(msg::cdr::decode<msg::TransitionModel>(msg::cdr::encode(tm)).provenance,
            sample_provenance());
}

}  // namespace
}  // namespace dvpf::msg_codec
