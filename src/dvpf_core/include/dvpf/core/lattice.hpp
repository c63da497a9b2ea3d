// The 4D state lattice (x, y, z, yaw) and multilinear memberships of continuous states.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

#include <Eigen/Core>

#include "dvpf/core/angle.hpp"

namespace dvpf::core {

/// A continuous state (x_m, y_m, z_m, yaw_rad) in the world frame. Yaw is any real number;
/// it is wrapped onto [-pi, pi) wherever the lattice needs it.
using State4 = Eigen::Vector4d;

/// A velocity (vx_mps, vy_mps, vz_mps, yaw_rate_radps) in the world frame.
using Velocity4 = Eigen::Vector4d;

/// One metric axis of the lattice: `bins` points from `min_m` to `max_m`, both included.
struct AxisSpec {
  double min_m = 0.0;
  double max_m = 1.0;
  int bins = 2;
};

/// The lattice geometry. Yaw has `yaw_bins` points at -pi + k * 2pi / yaw_bins, circular.
struct LatticeSpec {
  AxisSpec x{-2.5, 2.5, 34};
  AxisSpec y{-2.5, 2.5, 34};
  AxisSpec z{0.0, 2.0, 14};
  int yaw_bins = 16;

  bool operator==(const LatticeSpec& other) const;
};

/// Integer lattice coordinates (ix, iy, iz, iyaw).
using Coord4 = std::array<int, 4>;

/// The 16 lattice corners of a continuous state and their multilinear weights.
/// Invariants: weight[i] >= 0, sum(weight) == 1. `clamped` is true when the state lay outside
/// the metric bounds (x, y or z) and was clamped onto the boundary before interpolation.
struct Memberships {
  static constexpr int kCorners = 16;
  std::array<std::uint32_t, kCorners> index{};
  std::array<double, kCorners> weight{};
  bool clamped = false;
};

/// A 4D lattice over x, y, z (bounded) and yaw (circular).
///
/// Flat index layout: x is the innermost (contiguous) axis, then y, then z, yaw outermost:
/// index = ((iyaw * nz + iz) * ny + iy) * nx + ix. Every array over the lattice in DVPF (beliefs,
/// values, rewards) uses this layout so the innermost loops vectorise along x.
///
/// Out-of-lattice policy: memberships() clamps x, y, z onto [min, max] and reports it through
/// Memberships::clamped; it never returns an out-of-range index. Yaw is always wrapped.
/// Non-finite states are rejected with std::invalid_argument.
class Lattice {
 public:
  /// Throws std::invalid_argument naming the field when the spec is unusable
  /// (bins < 2 on a metric axis, yaw_bins < 3, max <= min, non-finite bounds, > 2^31 cells).
  explicit Lattice(const LatticeSpec& spec);

  const LatticeSpec& spec() const { return spec_; }
  int nx() const { return n_[0]; }
  int ny() const { return n_[1]; }
  int nz() const { return n_[2]; }
  int nyaw() const { return n_[3]; }
  /// Bin count of axis a (0 = x, 1 = y, 2 = z, 3 = yaw).
  int bins(int axis) const { return n_[static_cast<std::size_t>(axis)]; }
  std::size_t size() const { return size_; }
  /// Cell size of axis a: metres for x, y, z; radians for yaw.
  double cell(int axis) const { return cell_[static_cast<std::size_t>(axis)]; }
  /// Flat-index stride of axis a.
  std::size_t stride(int axis) const { return stride_[static_cast<std::size_t>(axis)]; }
  /// Length of the lattice diagonal over x, y, z in metres (used to normalise distances).
  double diagonal_m() const;

  std::size_t index(const Coord4& c) const {
    return ((static_cast<std::size_t>(c[3]) * n_[2] + static_cast<std::size_t>(c[2])) * n_[1] +
            static_cast<std::size_t>(c[1])) *
               n_[0] +
           static_cast<std::size_t>(c[0]);
  }
  Coord4 coord(std::size_t index) const;
  /// The continuous state at a lattice point (yaw in [-pi, pi)).
  State4 point(const Coord4& c) const;
  State4 point(std::size_t index) const { return point(coord(index)); }

  /// True when x, y, z lie within the metric bounds (yaw is always inside).
  bool contains(const State4& s) const;
  /// The state with x, y, z clamped onto the bounds and yaw wrapped onto [-pi, pi).
  State4 clamp(const State4& s) const;

  /// Continuous lattice coordinates of s (after clamping): u[a] in [0, bins-1] for metric axes,
  /// u[3] in [0, yaw_bins) for yaw.
  Eigen::Vector4d continuous_coord(const State4& s) const;

  /// Multilinear memberships of s over its 16 corners. For states inside the lattice
  /// sum_i weight_i * point(index_i) == s (yaw on the circle). Throws std::invalid_argument on
  /// a non-finite component.
  Memberships memberships(const State4& s) const;

  /// The flat index of c + (dx, dy, dz, dyaw): x, y, z clamped onto the lattice (the boundary
  /// fold that conserves probability mass), yaw wrapped around the circle.
  std::size_t neighbour(const Coord4& c, int dx, int dy, int dz, int dyaw) const {
    const auto clampi = [](int v, int n) { return v < 0 ? 0 : (v >= n ? n - 1 : v); };
    int yaw = c[3] + dyaw;
    yaw = yaw < 0 ? yaw + n_[3] : (yaw >= n_[3] ? yaw - n_[3] : yaw);
    return index(
        {clampi(c[0] + dx, n_[0]), clampi(c[1] + dy, n_[1]), clampi(c[2] + dz, n_[2]), yaw});
  }

  /// Difference b - a on the state manifold (yaw difference wrapped onto [-pi, pi)).
  static Eigen::Vector4d difference(const State4& a, const State4& b);

  std::string describe() const;

 private:
  LatticeSpec spec_;
  std::array<int, 4> n_{};
  std::array<double, 4> cell_{};
  std::array<std::size_t, 4> stride_{};
  std::size_t size_ = 0;
};

}  // namespace dvpf::core
