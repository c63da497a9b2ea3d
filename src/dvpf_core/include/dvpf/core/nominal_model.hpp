// A nominal transition model (the belief tracker's until a learned one arrives).
#pragma once

#include "dvpf/core/lattice.hpp"
#include "dvpf/core/transition_model.hpp"

namespace dvpf::core {

/// Basis action j moves one cell along its axis and direction with probability
/// `move_probability` and stays with the rest; action scale ActionScale::from_lattice. Throws
/// std::invalid_argument unless move_probability is in [0, 1], dt_s > 0 and the lattice valid.
DynamicsModel nominal_dynamics_model(const LatticeSpec& lattice, double dt_s,
                                     double move_probability);

}  // namespace dvpf::core
