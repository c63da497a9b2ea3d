// Small lattices and hand-made fields for the planner tests.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "dvpf/core/action_basis.hpp"
#include "dvpf/core/lattice.hpp"
#include "dvpf/msg_codec/policy_field_codec.hpp"
#include "dvpf/testing/fixtures.hpp"

namespace dvpf::planner::testing {

/// 9 x 9 x 5 x 4, 0.5 m cells (dvpf_testing's small lattice).
inline core::LatticeSpec small_spec() { return ::dvpf::testing::small_lattice_spec(); }

/// Q = 1 for action `best` and 0 for the others, in every cell.
inline msg_codec::DecodedPolicyField prefer_action(const core::LatticeSpec& spec, int best) {
  const core::Lattice l(spec);
  msg_codec::DecodedPolicyField f;
  f.lattice = spec;
  f.version = 1;
  f.q.assign(l.size() * core::kNumActions, 0.0F);
  for (std::size_t s = 0; s < l.size(); ++s)
    f.q[static_cast<std::size_t>(best) * l.size() + s] = 1.0F;
  return f;
}

/// A provenance that passes the planner's field checks.
inline msg::Provenance test_provenance() {
  msg::Provenance p;
  p.learner_version = "0.1.0+test";
  p.created_ns = 1'700'000'000'000'000'000;
  p.host = "test-host";
  p.job = "learn reward";
  p.request = {"test/1/1", 1};
  p.demonstrations = {{"circle.csv", 240, "fnv1a64:00000000deadbeef"}};
  return p;
}

/// The message of a Q-only field with a provenance that passes the checks and `limits`.
inline msg::PolicyField field_message(const core::Lattice& l, std::span<const float> q,
                                      std::uint64_t version,
                                      const core::VehicleLimits& limits = {}) {
  msg_codec::FieldParameters fp;
  fp.limits = limits;
  return msg_codec::encode_policy_field(l, q, nullptr, version, {}, fp, test_provenance());
}

}  // namespace dvpf::planner::testing
