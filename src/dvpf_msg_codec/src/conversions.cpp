#include "dvpf/msg_codec/conversions.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "dvpf/core/action_basis.hpp"

namespace dvpf::msg_codec {
namespace {

template <class... Args>
[[noreturn]] void fail(const Args&... args) {
  std::ostringstream o;
  (o << ... << args);
  throw ConversionError(o.str());
}

}  // namespace

core::VehicleLimits to_core(const msg::VehicleLimits& m) {
  const core::VehicleLimits l{m.max_speed_xy_mps, m.max_speed_z_mps, m.max_yaw_rate_radps,
                              m.max_accel_mps2};
  try {
    l.validate();
  } catch (const std::invalid_argument& e) {
    throw ConversionError(std::string("VehicleLimits: ") + e.what());
  }
  return l;
}

msg::VehicleLimits to_msg(const core::VehicleLimits& l) {
  return {l.max_speed_xy_mps, l.max_speed_z_mps, l.max_yaw_rate_radps, l.max_accel_mps2};
}

core::LatticeSpec to_core(const msg::LatticeSpec& m) {
  core::LatticeSpec s;
  s.x = {m.x_min_m, m.x_max_m, m.x_bins};
  s.y = {m.y_min_m, m.y_max_m, m.y_bins};
  s.z = {m.z_min_m, m.z_max_m, m.z_bins};
  s.yaw_bins = m.yaw_bins;
  return s;
}

msg::LatticeSpec to_msg(const core::LatticeSpec& s) {
  msg::LatticeSpec m;
  m.x_min_m = s.x.min_m;
  m.x_max_m = s.x.max_m;
  m.x_bins = s.x.bins;
  m.y_min_m = s.y.min_m;
  m.y_max_m = s.y.max_m;
  m.y_bins = s.y.bins;
  m.z_min_m = s.z.min_m;
  m.z_max_m = s.z.max_m;
  m.z_bins = s.z.bins;
  m.yaw_bins = s.yaw_bins;
  return m;
}

core::State4 to_state(const msg::PoseStamped& m) { return {m.x_m, m.y_m, m.z_m, m.yaw_rad}; }

core::Velocity4 to_velocity(const msg::VelocityCommand& m) {
  return {m.vx_mps, m.vy_mps, m.vz_mps, m.yaw_rate_radps};
}

core::DynamicsModel to_dynamics_model(const msg::TransitionModel& m) {
  core::DynamicsModel model;
  model.lattice = to_core(m.lattice);
  if (!(std::isfinite(m.dt_s) && m.dt_s > 0.0))
    fail("TransitionModel.dt_s = ", m.dt_s, ": must be > 0");
  model.dt_s = m.dt_s;
  try {
    const core::Lattice lattice(model.lattice);
    model.scale = core::ActionScale::from_lattice(lattice, m.dt_s);
    std::array<core::Kernel, core::kNumActions> kernels{};
    for (int a = 0; a < core::kNumActions; ++a) {
      for (int t = 0; t < core::kKernelTaps; ++t) {
        kernels[static_cast<std::size_t>(a)][static_cast<std::size_t>(t)] =
            m.kernels[static_cast<std::size_t>(a * msg::kTransitionTaps + t)];
      }
    }
    model.transition = core::TransitionModel::from_kernels(kernels);
  } catch (const std::invalid_argument& e) {
    fail("TransitionModel (version ", m.version, "): ", e.what());
  }
  return model;
}

msg::TransitionModel to_msg(const core::DynamicsModel& model, std::uint64_t version,
                            const msg::Provenance& provenance) {
  msg::TransitionModel m;
  m.lattice = to_msg(model.lattice);
  m.dt_s = model.dt_s;
  m.version = version;
  m.provenance = provenance;
  for (int a = 0; a < core::kNumActions; ++a) {
    for (int t = 0; t < core::kKernelTaps; ++t) {
      m.kernels[static_cast<std::size_t>(a * msg::kTransitionTaps + t)] =
          model.transition.kernel(a)[static_cast<std::size_t>(t)];
    }
  }
  return m;
}

core::SparseBelief to_core_belief(const msg::SparseBelief& m, const core::Lattice& lattice) {
  if (!(to_core(m.lattice) == lattice.spec())) {
    fail("SparseBelief lattice differs from the policy's lattice (", lattice.describe(), ")");
  }
  if (m.indices.size() != m.probabilities.size()) {
    fail("SparseBelief has ", m.indices.size(), " indices but ", m.probabilities.size(),
         " probabilities");
  }
  if (m.indices.empty()) fail("SparseBelief is empty");
  std::vector<std::size_t> order(m.indices.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return m.indices[a] < m.indices[b]; });
  core::SparseBelief b;
  b.index.reserve(order.size());
  b.prob.reserve(order.size());
  double sum = 0.0;
  for (std::size_t k = 0; k < order.size(); ++k) {
    const std::uint32_t idx = m.indices[order[k]];
    const double p = m.probabilities[order[k]];
    if (idx >= lattice.size())
      fail("SparseBelief.indices[", order[k], "] = ", idx, " >= ", lattice.size(), " cells");
    if (!std::isfinite(p) || p < 0.0) fail("SparseBelief.probabilities[", order[k], "] = ", p);
    if (k > 0 && idx == m.indices[order[k - 1]]) fail("SparseBelief index ", idx, " repeated");
    sum += p;
    if (p > 0.0) {
      b.index.push_back(idx);
      b.prob.push_back(p);
    }
  }
  if (std::abs(sum - 1.0) > 1e-6) fail("SparseBelief masses sum to ", sum, ", not 1");
  for (double& p : b.prob) p /= sum;
  return b;
}

msg::SparseBelief to_msg(const core::SparseBelief& belief, const core::Lattice& lattice,
                         const core::State4& mean, const msg::Header& header) {
  msg::SparseBelief m;
  m.header = header;
  m.lattice = to_msg(lattice.spec());
  m.indices = belief.index;
  m.probabilities = belief.prob;
  m.mean_x_m = mean[0];
  m.mean_y_m = mean[1];
  m.mean_z_m = mean[2];
  m.mean_yaw_rad = core::wrap_angle(mean[3]);
  return m;
}

msg::Odometry estimate_odometry(const core::SparseBelief& belief, const core::Lattice& lattice,
                                const core::State4& mean, const core::Velocity4& velocity,
                                const msg::Header& header, const std::string& child_frame_id) {
  msg::Odometry o;
  o.header = header;
  o.child_frame_id = child_frame_id;
  o.x_m = mean[0];
  o.y_m = mean[1];
  o.z_m = mean[2];
  o.yaw_rad = core::wrap_angle(mean[3]);
  o.vx_mps = velocity[0];
  o.vy_mps = velocity[1];
  o.vz_mps = velocity[2];
  o.yaw_rate_radps = velocity[3];
  Eigen::Matrix4d cov = Eigen::Matrix4d::Zero();
  for (std::size_t i = 0; i < belief.size(); ++i) {
    const Eigen::Vector4d d = core::Lattice::difference(mean, lattice.point(belief.index[i]));
    cov += belief.prob[i] * (d * d.transpose());
  }
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) o.covariance[static_cast<std::size_t>(r * 4 + c)] = cov(r, c);
  }
  return o;
}

}  // namespace dvpf::msg_codec
