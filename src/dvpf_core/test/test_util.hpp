// Shared helpers for dvpf_core tests.
#pragma once

#include <random>

#include "dvpf/core/action_basis.hpp"
#include "dvpf/core/lattice.hpp"
#include "dvpf/core/transition_model.hpp"

namespace dvpf::core::testing {

/// A ground-truth kernel set: action j moves one cell along its axis with probability
/// `p_move`, stays with 1 - p_move - p_side, and slips one cell sideways (along the next
/// axis) with p_side split over both directions.
inline TransitionModel axis_kernels(double p_move, double p_side) {
  std::array<Kernel, kNumActions> k{};
  for (int j = 0; j < kNumActions; ++j) {
    Kernel& kj = k[static_cast<std::size_t>(j)];
    kj.fill(0.0);
    std::array<int, 4> move{0, 0, 0, 0};
    move[static_cast<std::size_t>(action_axis(j))] = action_sign(j);
    kj[static_cast<std::size_t>(tap_index(move[0], move[1], move[2], move[3]))] += p_move;
    kj[static_cast<std::size_t>(kCentreTap)] += 1.0 - p_move - p_side;
    const int side = (action_axis(j) + 1) % 4;
    for (int s : {-1, 1}) {
      std::array<int, 4> o{0, 0, 0, 0};
      o[static_cast<std::size_t>(side)] = s;
      kj[static_cast<std::size_t>(tap_index(o[0], o[1], o[2], o[3]))] += p_side / 2.0;
    }
  }
  return TransitionModel::from_kernels(k);
}

inline LatticeSpec test_spec(int nx, int ny, int nz, int nyaw) {
  LatticeSpec s;
  s.x = {0.0, 0.1 * (nx - 1), nx};
  s.y = {0.0, 0.1 * (ny - 1), ny};
  s.z = {0.0, 0.1 * (nz - 1), nz};
  s.yaw_bins = nyaw;
  return s;
}

/// A random probability mix over the 8 actions (sparse: 1 to 3 active actions).
inline Beta random_beta(std::mt19937_64& rng) {
  std::uniform_int_distribution<int> pick(0, kNumActions - 1);
  std::uniform_real_distribution<double> u(0.05, 1.0);
  Beta b{};
  const int active = 1 + static_cast<int>(rng() % 3);
  double sum = 0.0;
  for (int i = 0; i < active; ++i) {
    const double w = u(rng);
    b[static_cast<std::size_t>(pick(rng))] += w;
    sum += w;
  }
  for (double& v : b) v /= sum;
  return b;
}

}  // namespace dvpf::core::testing
