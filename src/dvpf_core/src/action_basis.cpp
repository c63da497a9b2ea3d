#include "dvpf/core/action_basis.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace dvpf::core {

ActionScale ActionScale::from_lattice(const Lattice& lattice, double dt_s) {
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) {
    throw std::invalid_argument("ActionScale::from_lattice: dt_s must be finite and > 0 (got " +
                                std::to_string(dt_s) + ")");
  }
  return {lattice.cell(0) / dt_s, lattice.cell(1) / dt_s, lattice.cell(2) / dt_s,
          lattice.cell(3) / dt_s};
}

double ActionScale::axis(int a) const {
  switch (a) {
    case 0:
      return vx_mps;
    case 1:
      return vy_mps;
    case 2:
      return vz_mps;
    default:
      return yaw_rate_radps;
  }
}

ActionBasis::ActionBasis(const ActionScale& scale) : scale_(scale) {
  for (int a = 0; a < 4; ++a) {
    const double s = scale.axis(a);
    if (!(s > 0.0) || !std::isfinite(s)) {
      std::ostringstream err;
      err << "ActionBasis: nominal speed of axis " << a << " must be finite and > 0 (got " << s
          << ")";
      throw std::invalid_argument(err.str());
    }
  }
}

double ActionBasis::scaled_l1(const Velocity4& v) const {
  double l1 = 0.0;
  for (int a = 0; a < 4; ++a) l1 += std::abs(v[a] / scale_.axis(a));
  return l1;
}

Beta ActionBasis::beta(const Velocity4& v) const {
  for (int a = 0; a < 4; ++a) {
    if (!std::isfinite(v[a])) {
      std::ostringstream err;
      err << "ActionBasis::beta: velocity component " << a
          << " is not finite (velocity = " << v.transpose() << ")";
      throw std::invalid_argument(err.str());
    }
  }
  const double l1 = scaled_l1(v);
  if (l1 < kTinyL1) return uniform();
  Beta b{};
  for (int a = 0; a < 4; ++a) {
    const double c = v[a] / scale_.axis(a) / l1;
    b[static_cast<std::size_t>(2 * a)] = c > 0.0 ? c : 0.0;
    b[static_cast<std::size_t>(2 * a + 1)] = c < 0.0 ? -c : 0.0;
  }
  return b;
}

Velocity4 ActionBasis::velocity(const Beta& beta, double scaled_l1) const {
  Velocity4 v;
  for (int a = 0; a < 4; ++a) {
    v[a] = scaled_l1 *
           (beta[static_cast<std::size_t>(2 * a)] - beta[static_cast<std::size_t>(2 * a + 1)]) *
           scale_.axis(a);
  }
  return v;
}

int ActionBasis::dominant(const Beta& beta) {
  int best = 0;
  for (int j = 1; j < kNumActions; ++j) {
    if (beta[static_cast<std::size_t>(j)] > beta[static_cast<std::size_t>(best)]) best = j;
  }
  return best;
}

Beta ActionBasis::uniform() {
  Beta b{};
  b.fill(1.0 / kNumActions);
  return b;
}

}  // namespace dvpf::core
