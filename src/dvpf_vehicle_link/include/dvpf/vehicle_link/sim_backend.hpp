// The simulator (dvpf::sim::Simulator) as a VehicleBackend, with the simulated RGB-D camera.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "dvpf/sim/rgbd_camera.hpp"
#include "dvpf/sim/simulator.hpp"
#include "dvpf/vehicle_link/vehicle_backend.hpp"

namespace dvpf::vehicle_link {

struct SimBackendConfig {
  sim::SimulatorConfig simulator;
  /// Camera; none when empty.
  std::optional<sim::RgbdCameraParams> camera;
  /// Radius of the vehicle's sphere in the camera image [m].
  double vehicle_radius_m = 0.15;
};

class SimBackend final : public VehicleBackend {
 public:
  /// Builds the simulator (throws sim::SimError for an invalid config). The simulator's own
  /// command timeout is disabled: the node's CommandWatchdog is the one failsafe authority.
  explicit SimBackend(SimBackendConfig config);

  void set_mode(BackendMode mode) override;
  void set_velocity_command(const Command& command) override;
  void step(std::int64_t dt_ns) override;
  std::int64_t sim_time_ns() const override { return sim_->time_ns(); }
  std::vector<PoseSample> take_pose_samples() override;
  BackendStatus status() const override;
  CameraJob camera_job() override;

  const sim::Simulator& simulator() const { return *sim_; }

 private:
  SimBackendConfig config_;
  std::unique_ptr<sim::Simulator> sim_;
  std::optional<sim::RgbdCamera> camera_;
  std::uint64_t frames_ = 0;
};

}  // namespace dvpf::vehicle_link
