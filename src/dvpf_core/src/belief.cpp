#include "dvpf/core/belief.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace dvpf::core {

double SparseBelief::mass() const {
  double m = 0.0;
  for (double p : prob) m += p;
  return m;
}

SparseBelief SparseBelief::from_memberships(const Memberships& m) {
  std::array<std::pair<std::uint32_t, double>, Memberships::kCorners> cells{};
  for (int i = 0; i < Memberships::kCorners; ++i) {
    cells[static_cast<std::size_t>(i)] = {m.index[static_cast<std::size_t>(i)],
                                          m.weight[static_cast<std::size_t>(i)]};
  }
  std::sort(cells.begin(), cells.end());
  SparseBelief b;
  b.index.reserve(Memberships::kCorners);
  b.prob.reserve(Memberships::kCorners);
  for (const auto& [idx, w] : cells) {
    if (!b.index.empty() && b.index.back() == idx) {
      b.prob.back() += w;
    } else {
      b.index.push_back(idx);
      b.prob.push_back(w);
    }
  }
  // Drop exact zeros (states on lattice planes) so the support holds only mass.
  std::size_t out = 0;
  for (std::size_t i = 0; i < b.index.size(); ++i) {
    if (b.prob[i] > 0.0) {
      b.index[out] = b.index[i];
      b.prob[out] = b.prob[i];
      ++out;
    }
  }
  b.index.resize(out);
  b.prob.resize(out);
  return b;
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
