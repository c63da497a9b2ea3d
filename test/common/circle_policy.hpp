// A learned model and policy for integration tests that need one without training it: the
// DVPF default lattice (the planner's and the tracker's), a nominal transition model, and Q
// values whose vector field flies a horizontal circle (counter-clockwise seen from above)
// around (0, 0) at a given radius and height: the horizontal direction is the tangent plus a
// pull towards the radius, the vertical one a pull towards the height. Written in the learner
// service's persist_dir layout (docs/ARCHITECTURE.md: last_transition.dvpf, last_policy.dvpf,
// last_field.txt), so a learner service started on that folder republishes both at start,
// each with a provenance beside it (`.provenance`, msg_codec's text form: a hand-made policy
// names itself as its one demonstration), so planners with the default checks accept it.
//
// Needs dvpf_io, dvpf_core and dvpf_msg_codec (the consumer links them, e.g. through
// dvpf_planner::node).
#pragma once

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <vector>

#include "dvpf/core/action_basis.hpp"
#include "dvpf/core/lattice.hpp"
#include "dvpf/core/nominal_model.hpp"
#include "dvpf/io/config.hpp"
#include "dvpf/io/model_file.hpp"
#include "dvpf/io/policy_file.hpp"
#include "dvpf/msg_codec/provenance.hpp"

namespace dvpf::testing {

struct CirclePolicy {
  double radius_m = 0.8;
  double z_m = 1.0;
  /// Nominal speed of each axis (the action scale): the field flies at about this speed.
  double speed_mps = 0.3;
  /// Q = gain * (desired direction . basis direction); softmax temperature 1.
  double gain = 3.0;
};

/// Writes the model and the policy into `dir` (created). Throws on a write error.
inline void write_circle_policy(const std::filesystem::path& dir, const CirclePolicy& c = {}) {
  std::filesystem::create_directories(dir);
  const core::LatticeSpec spec = io::default_lattice_spec();
  core::DynamicsModel model = core::nominal_dynamics_model(spec, 0.0625, 0.2);
  model.scale = {c.speed_mps, c.speed_mps, c.speed_mps, 0.5};
  const core::Lattice lattice(spec);
  const std::size_t n = lattice.size();
  io::PolicyBundle b;
  b.dynamics = model;
  b.gamma = 0.95;
  b.options.limits.max_speed_xy_mps = 2.0;  // the simulated vehicle's (vehicle_link.yaml)
  b.options.limits.max_speed_z_mps = 1.0;
  b.options.limits.max_yaw_rate_radps = 2.0;
  // One nominal speed (scaled L1 1) everywhere; the field message carries the per-cell parts
  // only (the receiver's global mean is their ratio), so they must say it too.
  b.speed.weight.assign(n, 1.0);
  b.speed.weighted_speed.assign(n, 1.0);
  b.speed.global_mean = 1.0;
  b.speed.prior_weight = 1.0;
  std::vector<float> q(n * core::kNumActions, 0.0F);
  std::vector<float> v(n, 0.0F);
  for (std::size_t s = 0; s < n; ++s) {
    const core::State4 p = lattice.point(s);
    const double r = std::hypot(p[0], p[1]);
    double dx = 0.0, dy = 0.0;
    if (r > 1e-6) {
      const double pull = std::clamp(2.0 * (c.radius_m - r), -1.0, 1.0);
      dx = (-p[1] + pull * p[0]) / r;
      dy = (p[0] + pull * p[1]) / r;
    }
    const double dz = std::clamp(2.0 * (c.z_m - p[2]), -1.0, 1.0);
    const double d[core::kNumActions] = {dx, -dx, dy, -dy, dz, -dz, 0.0, 0.0};
    float best = -1e9F;
    for (int a = 0; a < core::kNumActions; ++a) {
      const auto qa = static_cast<float>(c.gain * d[a]);
      q[static_cast<std::size_t>(a) * n + s] = qa;
      best = std::max(best, qa);
    }
    v[s] = best;
  }
  b.dvpf = {q, q, v};
  b.vanilla = {q, q, v};
  io::save_dynamics_model(dir / "last_transition.dvpf", model);
  io::save_policy(dir / "last_policy.dvpf", b);
  std::ofstream(dir / "last_field.txt") << "dvpf\n";
  msg::Provenance prov;
  prov.learner_version = "test circle policy (hand-made)";
  prov.host = "test";
  prov.job = "write_circle_policy";
  msg::DemonstrationRef demo;
  demo.name = "circle_policy.hpp";
  demo.steps = 1;
  demo.digest = msg_codec::fnv1a64_digest(msg_codec::fnv1a64("circle policy"));
  prov.demonstrations.push_back(demo);
  for (const char* f : {"last_transition.dvpf.provenance", "last_policy.dvpf.provenance"}) {
    std::ofstream(dir / f) << msg_codec::provenance_to_text(prov);
  }
}

}  // namespace dvpf::testing
