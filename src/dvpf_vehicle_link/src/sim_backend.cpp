#include "dvpf/vehicle_link/sim_backend.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>

namespace dvpf::vehicle_link {

const char* to_string(BackendMode mode) {
  switch (mode) {
    case BackendMode::kIdle:
      return "idle";
    case BackendMode::kTakeoff:
      return "takeoff";
    case BackendMode::kHold:
      return "hold";
    case BackendMode::kLand:
      return "land";
    case BackendMode::kVelocity:
      return "velocity";
  }
  return "unknown";
}

namespace {

sim::FlightMode to_sim(BackendMode m) {
  switch (m) {
    case BackendMode::kIdle:
      return sim::FlightMode::kIdle;
    case BackendMode::kTakeoff:
      return sim::FlightMode::kTakeoff;
    case BackendMode::kHold:
      return sim::FlightMode::kHold;
    case BackendMode::kLand:
      return sim::FlightMode::kLand;
    case BackendMode::kVelocity:
      return sim::FlightMode::kVelocity;
  }
  return sim::FlightMode::kHold;
}

BackendMode from_sim(sim::FlightMode m) {
  switch (m) {
    case sim::FlightMode::kIdle:
      return BackendMode::kIdle;
    case sim::FlightMode::kTakeoff:
      return BackendMode::kTakeoff;
    case sim::FlightMode::kHold:
      return BackendMode::kHold;
    case sim::FlightMode::kLand:
      return BackendMode::kLand;
    case sim::FlightMode::kVelocity:
      return BackendMode::kVelocity;
    case sim::FlightMode::kPositionReference:
      return BackendMode::kVelocity;
  }
  return BackendMode::kIdle;
}

SimBackendConfig without_sim_timeout(SimBackendConfig c) {
  c.simulator.controller.command_timeout_s = 0.0;
  return c;
}

}  // namespace

SimBackend::SimBackend(SimBackendConfig config)
    : config_(without_sim_timeout(std::move(config))),
      sim_(std::make_unique<sim::Simulator>(config_.simulator)) {
  if (config_.camera) camera_.emplace(*config_.camera);
}

void SimBackend::set_mode(BackendMode mode) { sim_->set_mode(to_sim(mode)); }

void SimBackend::set_velocity_command(const Command& c) {
  if (!std::isfinite(c.vx_mps) || !std::isfinite(c.vy_mps) || !std::isfinite(c.vz_mps) ||
      !std::isfinite(c.yaw_rate_radps)) {
    throw std::invalid_argument("SimBackend::set_velocity_command: command is not finite");
  }
  sim::VelocityCommand cmd;
  cmd.v_W_mps = Eigen::Vector3d(c.vx_mps, c.vy_mps, c.vz_mps);
  cmd.yaw_rate_radps = c.yaw_rate_radps;
  sim_->set_velocity_command(cmd);
}

void SimBackend::step(std::int64_t dt_ns) { sim_->step(dt_ns); }

std::vector<PoseSample> SimBackend::take_pose_samples() {
  std::vector<PoseSample> out;
  for (const sim::MocapSample& s : sim_->take_mocap_samples()) {
    PoseSample p;
    p.t_sim_ns = s.t_ns;
    p.sequence = s.sequence;
    p.x_m = s.p_W_m.x();
    p.y_m = s.p_W_m.y();
    p.z_m = s.p_W_m.z();
    const Eigen::Quaterniond q(s.q_WB_wxyz[0], s.q_WB_wxyz[1], s.q_WB_wxyz[2], s.q_WB_wxyz[3]);
    const Eigen::Matrix3d r = q.normalized().toRotationMatrix();
    // ZYX (yaw, pitch, roll) Euler angles; yaw from the sample (it carries the mocap noise).
    p.roll_rad = std::atan2(r(2, 1), r(2, 2));
    p.pitch_rad = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
    p.yaw_rad = s.yaw_rad;
    out.push_back(p);
  }
  return out;
}

BackendStatus SimBackend::status() const {
  const sim::VehicleStatus s = sim_->status();
  BackendStatus b;
  b.t_sim_ns = s.t_ns;
  b.mode = from_sim(s.mode);
  b.armed = s.armed;
  b.landed = s.landed;
  b.collided = s.collided;
  b.battery_fraction = 1.0;
  return b;
}

VehicleBackend::CameraJob SimBackend::camera_job() {
  if (!camera_) return {};
  // Everything the render needs, captured now; RgbdCamera::render is const and thread-safe on
  // distinct output clouds, and the world never changes after construction.
  const sim::RgbdCamera* camera = &*camera_;
  const sim::World* world = &sim_->world();
  const Eigen::Vector3d p_W_m = sim_->true_state().p_W_m;
  const std::int64_t t_sim_ns = sim_->time_ns();
  const std::uint64_t seed = config_.simulator.seed * 1'000'003ULL + frames_++;
  const double radius_m = config_.vehicle_radius_m;
  return [camera, world, p_W_m, t_sim_ns, seed, radius_m](CloudFrame& out) {
    pcl::PointCloud<pcl::PointXYZRGB> cloud;
    camera->render(*world, p_W_m, radius_m, seed, cloud);
    out.t_sim_ns = t_sim_ns;
    out.frame_id = camera->params().express_in_world ? "world" : "camera_optical";
    out.xyz_m.clear();
    out.rgb.clear();
    out.xyz_m.reserve(cloud.size() * 3);
    out.rgb.reserve(cloud.size() * 3);
    for (const auto& pt : cloud.points) {
      if (!std::isfinite(pt.x) || !std::isfinite(pt.y) || !std::isfinite(pt.z)) continue;
      out.xyz_m.insert(out.xyz_m.end(), {pt.x, pt.y, pt.z});
      out.rgb.insert(out.rgb.end(), {pt.r, pt.g, pt.b});
    }
  };
}

}  // namespace dvpf::vehicle_link
