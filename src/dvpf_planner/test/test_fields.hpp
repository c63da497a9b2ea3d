// Small lattices and hand-made fields for the planner tests.
#pragma once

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

}  // namespace dvpf::planner::testing
