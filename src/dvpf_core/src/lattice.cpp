#include "dvpf/core/lattice.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace dvpf::core {

bool LatticeSpec::operator==(const LatticeSpec& o) const {
  const auto eq = [](const AxisSpec& a, const AxisSpec& b) {
    return a.min_m == b.min_m && a.max_m == b.max_m && a.bins == b.bins;
  };
  return eq(x, o.x) && eq(y, o.y) && eq(z, o.z) && yaw_bins == o.yaw_bins;
}

namespace {
void check_axis(const AxisSpec& a, const char* name) {
  std::ostringstream err;
  if (!std::isfinite(a.min_m) || !std::isfinite(a.max_m)) {
    err << "lattice axis " << name << ": bounds must be finite (min=" << a.min_m
        << ", max=" << a.max_m << ")";
  } else if (a.max_m <= a.min_m) {
    err << "lattice axis " << name << ": max (" << a.max_m << ") must exceed min (" << a.min_m
        << ")";
  } else if (a.bins < 2) {
    err << "lattice axis " << name << ": bins must be >= 2 (got " << a.bins << ")";
  }
  if (!err.str().empty()) throw std::invalid_argument(err.str());
}
}  // namespace

Lattice::Lattice(const LatticeSpec& spec) : spec_(spec) {
  check_axis(spec.x, "x");
  check_axis(spec.y, "y");
  check_axis(spec.z, "z");
  if (spec.yaw_bins < 3) {
    throw std::invalid_argument("lattice yaw_bins must be >= 3 (got " +
                                std::to_string(spec.yaw_bins) + ")");
  }
  n_ = {spec.x.bins, spec.y.bins, spec.z.bins, spec.yaw_bins};
  const AxisSpec* axes[3] = {&spec.x, &spec.y, &spec.z};
  for (int a = 0; a < 3; ++a) {
    cell_[static_cast<std::size_t>(a)] = (axes[a]->max_m - axes[a]->min_m) / (axes[a]->bins - 1);
  }
  cell_[3] = kTwoPi / spec.yaw_bins;
  std::size_t s = 1;
  for (std::size_t a = 0; a < 4; ++a) {
    stride_[a] = s;
    s *= static_cast<std::size_t>(n_[a]);
  }
  if (s > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max())) {
    throw std::invalid_argument("lattice has too many cells (" + std::to_string(s) + ")");
  }
  size_ = s;
}

double Lattice::diagonal_m() const {
  const double dx = spec_.x.max_m - spec_.x.min_m;
  const double dy = spec_.y.max_m - spec_.y.min_m;
  const double dz = spec_.z.max_m - spec_.z.min_m;
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

Coord4 Lattice::coord(std::size_t index) const {
  Coord4 c{};
  for (std::size_t a = 0; a < 4; ++a) {
    c[a] = static_cast<int>(index % static_cast<std::size_t>(n_[a]));
    index /= static_cast<std::size_t>(n_[a]);
  }
  return c;
}

State4 Lattice::point(const Coord4& c) const {
  return {spec_.x.min_m + c[0] * cell_[0], spec_.y.min_m + c[1] * cell_[1],
          spec_.z.min_m + c[2] * cell_[2], -kPi + c[3] * cell_[3]};
}

bool Lattice::contains(const State4& s) const {
  return s[0] >= spec_.x.min_m && s[0] <= spec_.x.max_m && s[1] >= spec_.y.min_m &&
         s[1] <= spec_.y.max_m && s[2] >= spec_.z.min_m && s[2] <= spec_.z.max_m;
}

State4 Lattice::clamp(const State4& s) const {
  return {std::clamp(s[0], spec_.x.min_m, spec_.x.max_m),
          std::clamp(s[1], spec_.y.min_m, spec_.y.max_m),
          std::clamp(s[2], spec_.z.min_m, spec_.z.max_m), wrap_angle(s[3])};
}

Eigen::Vector4d Lattice::continuous_coord(const State4& s) const {
  const State4 c = clamp(s);
  Eigen::Vector4d u;
  u[0] = (c[0] - spec_.x.min_m) / cell_[0];
  u[1] = (c[1] - spec_.y.min_m) / cell_[1];
  u[2] = (c[2] - spec_.z.min_m) / cell_[2];
  u[3] = (c[3] + kPi) / cell_[3];
  if (u[3] >= n_[3]) u[3] -= n_[3];
  return u;
}

Memberships Lattice::memberships(const State4& s) const {
  for (int a = 0; a < 4; ++a) {
    if (!std::isfinite(s[a])) {
      std::ostringstream err;
      err << "memberships: state component " << a << " is not finite (state = " << s.transpose()
          << ")";
      throw std::invalid_argument(err.str());
    }
  }
  Memberships m;
  m.clamped = !contains(s);
  const Eigen::Vector4d u = continuous_coord(s);
  std::array<int, 4> lo{};
  std::array<int, 4> hi{};
  std::array<double, 4> frac{};
  for (std::size_t a = 0; a < 4; ++a) {
    const int n = n_[a];
    int i = static_cast<int>(std::floor(u[static_cast<int>(a)]));
    double f = u[static_cast<int>(a)] - i;
    if (a < 3) {
      // Metric axis: the upper bound itself belongs to the last cell pair.
      if (i >= n - 1) {
        i = n - 2;
        f = 1.0;
      }
      if (i < 0) {
        i = 0;
        f = 0.0;
      }
      lo[a] = i;
      hi[a] = i + 1;
    } else {
      if (i >= n) i -= n;
      if (i < 0) i += n;
      lo[a] = i;
      hi[a] = (i + 1) % n;
    }
    frac[a] = std::clamp(f, 0.0, 1.0);
  }
  for (int corner = 0; corner < Memberships::kCorners; ++corner) {
    Coord4 c{};
    double w = 1.0;
    for (std::size_t a = 0; a < 4; ++a) {
      const bool upper = (corner >> a) & 1;
      c[a] = upper ? hi[a] : lo[a];
      w *= upper ? frac[a] : 1.0 - frac[a];
    }
    m.index[static_cast<std::size_t>(corner)] = static_cast<std::uint32_t>(index(c));
    m.weight[static_cast<std::size_t>(corner)] = w;
  }
  return m;
}

Eigen::Vector4d Lattice::difference(const State4& a, const State4& b) {
  Eigen::Vector4d d = b - a;
  d[3] = wrap_angle(d[3]);
  return d;
}

std::string Lattice::describe() const {
  std::ostringstream os;
  os << n_[0] << "x" << n_[1] << "x" << n_[2] << "x" << n_[3] << " (" << size_ << " cells; x ["
     << spec_.x.min_m << ", " << spec_.x.max_m << "] m, y [" << spec_.y.min_m << ", "
     << spec_.y.max_m << "] m, z [" << spec_.z.min_m << ", " << spec_.z.max_m << "] m, cells "
     << cell_[0] << " x " << cell_[1] << " x " << cell_[2] << " m, yaw " << cell_[3] << " rad)";
  return os.str();
}

}  // namespace dvpf::core
