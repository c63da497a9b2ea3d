#include "dvpf/core/demonstration.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace dvpf::core {

Velocity4 Demonstration::executed_velocity(std::size_t t) const {
  return Lattice::difference(state.at(t), state.at(t + 1)) / dt_s;
}

void Demonstration::validate() const {
  std::ostringstream err;
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) {
    err << "demonstration '" << name << "': dt_s must be finite and > 0 (got " << dt_s << ")";
  } else if (!state.empty() && state.size() != action.size() + 1) {
    err << "demonstration '" << name << "': " << state.size() << " states need " << state.size() - 1
        << " actions, got " << action.size();
  } else if (state.empty() && !action.empty()) {
    err << "demonstration '" << name << "': actions without states";
  } else {
    for (std::size_t t = 0; t < state.size(); ++t) {
      if (!state[t].allFinite()) {
        err << "demonstration '" << name << "': state " << t << " is not finite";
        break;
      }
    }
    for (std::size_t t = 0; t < action.size() && err.str().empty(); ++t) {
      if (!action[t].allFinite()) {
        err << "demonstration '" << name << "': action " << t << " is not finite";
      }
    }
  }
  if (!err.str().empty()) throw std::invalid_argument(err.str());
}

}  // namespace dvpf::core
