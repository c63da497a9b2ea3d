#include "dvpf/core/step_selection.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace dvpf::core {

void StepSelection::validate() const {
  const auto fail = [](const char* field, double value, const char* want) {
    std::ostringstream os;
    os << "StepSelection." << field << " = " << value << ": must be " << want;
    throw std::invalid_argument(os.str());
  };
  if (!(min_scaled_l1 >= 0.0)) fail("min_scaled_l1", min_scaled_l1, ">= 0");
  if (!(min_window_speed_mps >= 0.0) || !std::isfinite(min_window_speed_mps))
    fail("min_window_speed_mps", min_window_speed_mps, "finite and >= 0");
  if (!(speed_window_s >= 0.0) || !std::isfinite(speed_window_s))
    fail("speed_window_s", speed_window_s, "finite and >= 0");
  if (std::isnan(min_altitude_m)) fail("min_altitude_m", min_altitude_m, "not NaN");
  if (!(cruise_band_m >= 0.0)) fail("cruise_band_m", cruise_band_m, ">= 0");
  if (!(landing_max_xy_speed_mps >= 0.0) || !std::isfinite(landing_max_xy_speed_mps))
    fail("landing_max_xy_speed_mps", landing_max_xy_speed_mps, "finite and >= 0");
}

std::vector<bool> select_steps(const Demonstration& d, const ActionBasis& basis,
                               const StepSelection& sel) {
  const std::size_t n = d.steps();
  std::vector<bool> keep(n, false);
  if (n == 0) return keep;
  double min_z = sel.min_altitude_m;
  if (std::isfinite(sel.cruise_band_m)) {
    double top = -std::numeric_limits<double>::infinity();
    for (const State4& s : d.state) top = std::max(top, s.z());
    min_z = std::max(min_z, top - sel.cruise_band_m);
  }
  const auto half = static_cast<std::size_t>(std::llround(sel.speed_window_s / (2.0 * d.dt_s)));
  const std::size_t last = d.state.size() - 1;
  const auto window = [&](std::size_t t) {
    const std::size_t a = t >= half ? t - half : 0;
    const std::size_t b = std::min(last, t + std::max<std::size_t>(half, 1));
    return std::pair{a, b};
  };
  std::size_t end = n;  // steps [end, n) are the landing
  if (sel.skip_landing) {
    while (end > 0) {
      const auto [a, b] = window(end - 1);
      const double xy = (d.state[b].head<2>() - d.state[a].head<2>()).norm() /
                        (static_cast<double>(b - a) * d.dt_s);
      if (xy >= sel.landing_max_xy_speed_mps) break;
      --end;
    }
  }
  for (std::size_t t = 0; t < end; ++t) {
    if (basis.scaled_l1(d.action[t]) < sel.min_scaled_l1 || d.state[t].z() < min_z) continue;
    if (sel.min_window_speed_mps > 0.0) {
      const auto [a, b] = window(t);
      const double speed = (d.state[b].head<3>() - d.state[a].head<3>()).norm() /
                           (static_cast<double>(b - a) * d.dt_s);
      if (speed < sel.min_window_speed_mps) continue;
    }
    keep[t] = true;
  }
  return keep;
}

}  // namespace dvpf::core
