#include "dvpf/core/nominal_model.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "dvpf/core/action_basis.hpp"

namespace dvpf::core {

DynamicsModel nominal_dynamics_model(const LatticeSpec& lattice, double dt_s,
                                     double move_probability) {
  if (!(move_probability >= 0.0 && move_probability <= 1.0)) {
    throw std::invalid_argument("nominal move_probability = " + std::to_string(move_probability) +
                                ": must be in [0, 1]");
  }
  if (!(std::isfinite(dt_s) && dt_s > 0.0)) {
    throw std::invalid_argument("dt_s = " + std::to_string(dt_s) + ": must be > 0");
  }
  const Lattice l(lattice);
  DynamicsModel m;
  m.lattice = lattice;
  m.dt_s = dt_s;
  m.scale = ActionScale::from_lattice(l, dt_s);
  std::array<Kernel, kNumActions> kernels{};
  for (int j = 0; j < kNumActions; ++j) {
    std::array<int, 4> off{0, 0, 0, 0};
    off[static_cast<std::size_t>(action_axis(j))] = action_sign(j);
    Kernel& k = kernels[static_cast<std::size_t>(j)];
    k[kCentreTap] = 1.0 - move_probability;
    k[static_cast<std::size_t>(tap_index(off[0], off[1], off[2], off[3]))] += move_probability;
  }
  m.transition = TransitionModel::from_kernels(kernels);
  return m;
}

}  // namespace dvpf::core
