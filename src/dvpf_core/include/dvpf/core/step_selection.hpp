// Which demonstration steps a stationary policy is learned from: steps that move (not hovers
// or rest on the floor), optionally only the cruise phase. Shared by reward learning and the
// speed model so both see the same steps.
#pragma once

#include <limits>
#include <vector>

#include "dvpf/core/action_basis.hpp"
#include "dvpf/core/demonstration.hpp"

namespace dvpf::core {

/// A step t of a demonstration is selected when all of these hold:
///  - its action's scaled L1 speed is >= min_scaled_l1 (ActionBasis::scaled_l1: a step with
///    no speed has no direction);
///  - its windowed speed is >= min_window_speed_mps: |p(t + h) - p(t - h)| / (2 h dt) in m/s
///    over x, y, z, with h = round(speed_window_s / (2 dt)) steps, clipped at the ends of the
///    demonstration (a window under one step measures the step itself: p(t + 1) - p(t)). A hover is
///    a pause in the demonstration, not a place: its velocity is position-hold jitter in every
///    direction, and a stationary policy trained on it learns "no preferred direction" there, i.e.
///    a fixed point that the demonstrator left after some time (which a policy of the state alone
///    cannot know). The net displacement over a window separates jitter (it cancels) from slow
///    purposeful motion (it adds up);
///  - z >= min_altitude_m (resting on and lifting off the floor, where descending actions fold
///    back onto the bottom layer of the lattice);
///  - z >= (that demonstration's highest z) - cruise_band_m (only the cruise phase);
///  - with skip_landing, t is not in the demonstration's landing: the longest run of steps at
///    its end whose windowed horizontal speed |p_xy(t + h) - p_xy(t - h)| / (2 h dt) is below
///    landing_max_xy_speed_mps (the last hover, the descent and the rest on the floor). A
///    policy of the state alone cannot count laps: where the flight lands on its own path, the
///    descent teaches "go down" in the cells the laps fly through, and the field lands there
///    on the first pass. Without the landing it keeps flying the path (landing is then the
///    operator's command, as on the real vehicle).
struct StepSelection {
  double min_scaled_l1 = 1e-3;
  double min_window_speed_mps = 0.0;
  double speed_window_s = 1.0;
  double min_altitude_m = -std::numeric_limits<double>::infinity();
  double cruise_band_m = std::numeric_limits<double>::infinity();
  bool skip_landing = false;
  double landing_max_xy_speed_mps = 0.2;

  /// Throws std::invalid_argument naming the field (negative thresholds or window, NaN).
  void validate() const;
};

/// selected[t] for every step t of d (d.steps() entries). Precondition: d.validate() passes.
std::vector<bool> select_steps(const Demonstration& d, const ActionBasis& basis,
                               const StepSelection& selection);

}  // namespace dvpf::core
