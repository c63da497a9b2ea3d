#include "dvpf/core/belief.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

namespace dvpf::core {

double SparseBelief::mass() const {
  double m = 0.0;
  for (double p : prob) m += p;
  return m;
}

SparseBelief SparseBelief::from_memberships(const Memberships& m) {
  SparseBelief b;
  b.assign_memberships(m);
  return b;
}

void SparseBelief::assign_memberships(const Memberships& m) {
  std::array<std::pair<std::uint32_t, double>, Memberships::kCorners> cells{};
  for (int i = 0; i < Memberships::kCorners; ++i) {
    cells[static_cast<std::size_t>(i)] = {m.index[static_cast<std::size_t>(i)],
                                          m.weight[static_cast<std::size_t>(i)]};
  }
  std::sort(cells.begin(), cells.end());
  clear();
  index.reserve(Memberships::kCorners);
  prob.reserve(Memberships::kCorners);
  // Corners merge when the state lies on a lattice plane or the yaw axis wraps onto itself;
  // exact zeros (states on lattice planes) are dropped so the support holds only mass.
  for (const auto& [idx, w] : cells) {
    if (!index.empty() && index.back() == idx) {
      prob.back() += w;
    } else if (w > 0.0) {
      index.push_back(idx);
      prob.push_back(w);
    }
  }
}

SparseBelief SparseBelief::from_dense(std::span<const double> dense, double threshold) {
  SparseBelief b;
  for (std::size_t i = 0; i < dense.size(); ++i) {
    if (dense[i] > threshold) {
      b.index.push_back(static_cast<std::uint32_t>(i));
      b.prob.push_back(dense[i]);
    }
  }
  return b;
}

void SparseBelief::to_dense(std::span<double> dense) const {
  std::fill(dense.begin(), dense.end(), 0.0);
  for (std::size_t i = 0; i < index.size(); ++i) {
    if (index[i] >= dense.size()) {
      throw std::out_of_range("SparseBelief::to_dense: index " + std::to_string(index[i]) +
                              " outside a lattice of " + std::to_string(dense.size()) + " cells");
    }
    dense[index[i]] += prob[i];
  }
}

namespace {
template <class Get>
State4 mean_impl(const Lattice& lattice, std::size_t n, Get get) {
  double m = 0.0;
  double sx = 0.0;
  double sy = 0.0;
  double sz = 0.0;
  double sc = 0.0;
  double ss = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const auto [idx, p] = get(i);
    if (p == 0.0) continue;
    const State4 s = lattice.point(idx);
    m += p;
    sx += p * s[0];
    sy += p * s[1];
    sz += p * s[2];
    sc += p * std::cos(s[3]);
    ss += p * std::sin(s[3]);
  }
  if (m <= 0.0) throw std::invalid_argument("mean_state: belief has no mass");
  return {sx / m, sy / m, sz / m, std::atan2(ss, sc)};
}
}  // namespace

State4 mean_state(const Lattice& lattice, const SparseBelief& b) {
  return mean_impl(lattice, b.size(), [&](std::size_t i) {
    return std::pair<std::size_t, double>{b.index[i], b.prob[i]};
  });
}

State4 mean_state(const Lattice& lattice, std::span<const double> dense) {
  return mean_impl(lattice, dense.size(), [&](std::size_t i) {
    return std::pair<std::size_t, double>{i, dense[i]};
  });
}

}  // namespace dvpf::core
