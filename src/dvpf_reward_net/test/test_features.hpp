// Shared by the reward network tests: a feature grid of seeded uniform values on a lattice.
#pragma once

#include <cstddef>
#include <cstdint>
#include <random>

#include "dvpf/core/lattice.hpp"
#include "dvpf/reward_net/color_map.hpp"

namespace dvpf::reward_net {

/// kFeatureChannels channels of U(0, 1) values on `lattice`, from `seed`.
inline FeatureGrid random_features(const core::Lattice& lattice, std::uint64_t seed) {
  FeatureGrid g;
  g.nx = lattice.nx();
  g.ny = lattice.ny();
  g.nz = lattice.nz();
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> u(0.0F, 1.0F);
  const std::size_t n = static_cast<std::size_t>(kFeatureChannels) * g.cells();
  g.data.reserve(n);
  for (std::size_t i = 0; i < n; ++i) g.data.push_back(u(rng));
  return g;
}

}  // namespace dvpf::reward_net
