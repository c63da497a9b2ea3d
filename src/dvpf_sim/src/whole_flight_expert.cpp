#include "dvpf/sim/whole_flight_expert.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>

#include "dvpf/sim/error.hpp"
#include "dvpf/sim/sim_time.hpp"
#include "random.hpp"

namespace dvpf::sim {
namespace {

double smoothstep(double u) {
  u = std::clamp(u, 0.0, 1.0);
  return u * u * (3.0 - 2.0 * u);
}

constexpr double kMaxFlight_s = 600.0;

// One flight phase the loop below runs until done() is true.
enum class Phase { kTakeoff, kHover, kTransitOut, kManoeuvre, kTransitIn, kHoverIn, kLand };

}  // namespace

void WholeFlightParams::validate() const {
  const auto need = [](bool ok, const char* field, double v) {
    if (!ok) {
      std::ostringstream os;
      os << "WholeFlightParams: field '" << field << "' is invalid: " << v;
      throw SimError(os.str());
    }
  };
  need(std::isfinite(rate_hz) && rate_hz >= 10.0 && rate_hz <= 1000.0, "rate_hz", rate_hz);
  need(std::isfinite(hover_s) && hover_s >= 0.0 && hover_s <= 60.0, "hover_s", hover_s);
  need(std::isfinite(transit_speed_mps) && transit_speed_mps > 0.05 && transit_speed_mps <= 2.0,
       "transit_speed_mps", transit_speed_mps);
  need(std::isfinite(manoeuvre_s) && manoeuvre_s >= 0.0 && manoeuvre_s <= 3600.0, "manoeuvre_s",
       manoeuvre_s);
  need(std::isfinite(segment_min_s) && segment_min_s >= 0.1, "segment_min_s", segment_min_s);
  need(std::isfinite(segment_max_s) && segment_max_s >= segment_min_s, "segment_max_s",
       segment_max_s);
  need(std::isfinite(ramp_s) && ramp_s >= 0.0 && ramp_s <= segment_min_s, "ramp_s", ramp_s);
  need(std::isfinite(min_speed_mps) && min_speed_mps > 0.0, "min_speed_mps", min_speed_mps);
  need(std::isfinite(max_speed_mps) && max_speed_mps >= min_speed_mps && max_speed_mps <= 2.5,
       "max_speed_mps", max_speed_mps);
  need(yaw_probability >= 0.0 && yaw_probability <= 1.0, "yaw_probability", yaw_probability);
  need(std::isfinite(max_yaw_rate_radps) && max_yaw_rate_radps >= 0.3 && max_yaw_rate_radps <= 3.0,
       "max_yaw_rate_radps", max_yaw_rate_radps);
  need(std::isfinite(half_extent_m) && half_extent_m >= 0.5, "half_extent_m", half_extent_m);
  need(std::isfinite(min_z_m) && min_z_m >= 0.3, "min_z_m", min_z_m);
  need(std::isfinite(max_z_m) && max_z_m >= min_z_m + 0.3, "max_z_m", max_z_m);
}

Demonstration fly_whole_flight(Simulator& sim, const WholeFlightParams& p,
                               const std::atomic<bool>* stop) {
  p.validate();
  std::mt19937_64 rng(detail::mix_seed(p.seed, 77));
  Demonstration demo;
  demo.rate_hz = p.rate_hz;
  const std::int64_t dt_ns = to_nanos(1.0 / p.rate_hz);
  const double dt_s = to_seconds(dt_ns);
  const double e = p.half_extent_m;
  const auto random_point = [&] {
    return Eigen::Vector3d(detail::uniform(rng, -0.6 * e, 0.6 * e),
                           detail::uniform(rng, -0.6 * e, 0.6 * e),
                           detail::uniform(rng, p.min_z_m + 0.1, p.max_z_m - 0.1));
  };
  const Eigen::Vector3d manoeuvre_start = random_point();
  Eigen::Vector3d landing = random_point();

  Phase phase = Phase::kTakeoff;
  sim.set_mode(FlightMode::kTakeoff);
  double phase_t = 0.0;
  // Transit: a smoothstep from `from` to `to` over transit_s, yaw held.
  Eigen::Vector3d from = Eigen::Vector3d::Zero(), to = Eigen::Vector3d::Zero();
  double transit_s = 1.0, hold_yaw = 0.0;
  // Manoeuvre: the previous and current segment's command, the ramp between them, the end.
  VelocityCommand cmd, previous;
  double segment_start = 0.0, segment_end = 0.0;
  Eigen::Vector3d p_obs = sim.true_state().p_W_m;
  double yaw_obs = sim.true_state().yaw_rad();
  const auto start_transit = [&](const Eigen::Vector3d& target) {
    from = p_obs;
    to = target;
    transit_s = std::max(1.0, 1.5 * (to - from).norm() / p.transit_speed_mps);
    hold_yaw = yaw_obs;
    sim.set_mode(FlightMode::kPositionReference);
  };
  const auto reference = [&](double t) {
    PositionReference r;
    const double u = smoothstep(t / transit_s);
    r.p_W_m = from + u * (to - from);
    r.yaw_rad = hold_yaw;
    return r;
  };
  const Eigen::Vector3d lo(-e, -e, p.min_z_m), hi(e, e, p.max_z_m);
  // Leaving the box while still heading out: the pilot starts a new segment at once.
  const auto heading_out = [&] {
    for (int a = 0; a < 3; ++a) {
      if ((p_obs[a] > hi[a] && cmd.v_W_mps[a] >= 0.0) ||
          (p_obs[a] < lo[a] && cmd.v_W_mps[a] <= 0.0)) {
        return true;
      }
    }
    return false;
  };
  const auto new_segment = [&] {
    VelocityCommand c;
    const double speed = detail::uniform(rng, p.min_speed_mps, p.max_speed_mps);
    if (detail::uniform01(rng) < 0.5) {  // along one axis
      const int axis = detail::uniform_int(rng, 0, 2);
      const double sign = detail::uniform01(rng) < 0.5 ? -1.0 : 1.0;
      c.v_W_mps[axis] = sign * (axis == 2 ? 0.5 : 1.0) * speed;
    } else {  // any horizontal direction, some climb or descent
      const double heading = detail::uniform(rng, -kPi, kPi);
      c.v_W_mps = speed * Eigen::Vector3d(std::cos(heading), std::sin(heading),
                                          0.5 * detail::uniform(rng, -0.5, 0.5));
    }
    if (detail::uniform01(rng) < p.yaw_probability) {
      c.yaw_rate_radps = (detail::uniform01(rng) < 0.5 ? -1.0 : 1.0) *
                         detail::uniform(rng, 0.3, p.max_yaw_rate_radps);
    }
    const double duration = detail::uniform(rng, p.segment_min_s, p.segment_max_s);
    // Turn back before the edges: where the segment would end outside, reverse that axis;
    // outside already (a drift the commands do not see), head back at least at min speed.
    const Eigen::Vector3d end = p_obs + c.v_W_mps * duration;
    for (int a = 0; a < 3; ++a) {
      const double floor_mps = (a == 2 ? 0.5 : 1.0) * p.min_speed_mps;
      if (p_obs[a] > hi[a]) {
        c.v_W_mps[a] = -std::max(std::abs(c.v_W_mps[a]), floor_mps);
      } else if (p_obs[a] < lo[a]) {
        c.v_W_mps[a] = std::max(std::abs(c.v_W_mps[a]), floor_mps);
      } else if ((end[a] < lo[a] && c.v_W_mps[a] < 0.0) || (end[a] > hi[a] && c.v_W_mps[a] > 0.0)) {
        c.v_W_mps[a] = -c.v_W_mps[a];
      }
    }
    previous = cmd;
    cmd = c;
    segment_start = phase_t;
    segment_end = phase_t + duration;
  };
  // The command a pilot's stick gives: a smooth ramp from the previous segment's command.
  const auto ramped = [&] {
    const double u = p.ramp_s > 0.0 ? smoothstep((phase_t - segment_start) / p.ramp_s) : 1.0;
    VelocityCommand c;
    c.v_W_mps = previous.v_W_mps + u * (cmd.v_W_mps - previous.v_W_mps);
    c.yaw_rate_radps = previous.yaw_rate_radps + u * (cmd.yaw_rate_radps - previous.yaw_rate_radps);
    return c;
  };

  const auto max_steps = static_cast<std::size_t>(kMaxFlight_s * p.rate_hz);
  for (std::size_t k = 0; k < max_steps; ++k) {
    if (stop && stop->load()) break;
    bool fresh = false;
    for (const MocapSample& s : sim.take_mocap_samples()) {
      p_obs = s.p_W_m;
      yaw_obs = s.yaw_rad;
      fresh = true;
    }
    VelocityCommand recorded;  // zero outside the manoeuvre
    const FlightMode mode = sim.status().mode;
    switch (phase) {
      case Phase::kTakeoff:
        if (mode == FlightMode::kHold) {
          phase = Phase::kHover;
          phase_t = 0.0;
        }
        break;
      case Phase::kHover:
        if (phase_t >= p.hover_s) {
          start_transit(manoeuvre_start);
          phase = Phase::kTransitOut;
          phase_t = 0.0;
        }
        break;
      case Phase::kTransitOut:
      case Phase::kTransitIn:
        sim.set_position_reference(reference(phase_t));
        if (phase_t >= transit_s + 0.5) {
          phase_t = 0.0;
          if (phase == Phase::kTransitOut) {
            phase = Phase::kManoeuvre;
            sim.set_mode(FlightMode::kVelocity);
            new_segment();
          } else {
            phase = Phase::kHoverIn;
            sim.set_mode(FlightMode::kHold);
          }
        }
        break;
      case Phase::kManoeuvre:
        if (phase_t >= p.manoeuvre_s) {
          sim.set_mode(FlightMode::kHold);
          start_transit(landing);
          phase = Phase::kTransitIn;
          phase_t = 0.0;
          break;
        }
        if (phase_t >= segment_end || heading_out()) new_segment();
        recorded = ramped();
        sim.set_velocity_command(recorded);
        break;
      case Phase::kHoverIn:
        if (phase_t >= p.hover_s) {
          sim.set_mode(FlightMode::kLand);
          phase = Phase::kLand;
          phase_t = 0.0;
        }
        break;
      case Phase::kLand:
        if (mode == FlightMode::kIdle) demo.completed = true;
        break;
    }
    if (demo.completed) break;
    if (fresh) {
      demo.samples.push_back(DemoSample{to_seconds(sim.time_ns()), p_obs, yaw_obs, recorded});
    }
    sim.step(dt_ns);
    phase_t += dt_s;
  }
  demo.collided = sim.status().collided;
  demo.min_clearance_m = sim.min_clearance_m();
  return demo;
}

}  // namespace dvpf::sim
