// Recorded demonstrations and the demonstration CSV format shared with the learner.
#pragma once

#include <filesystem>
#include <limits>
#include <ostream>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "dvpf/sim/flight_controller.hpp"

namespace dvpf::sim {

/// One row: the executed (mocap-observed) pose at t and the velocity commanded at t.
struct DemoSample {
  double t_s = 0.0;
  Eigen::Vector3d p_W_m = Eigen::Vector3d::Zero();
  double yaw_rad = 0.0;
  VelocityCommand command;
};

/// A recorded flight and its quality figures.
struct Demonstration {
  std::vector<DemoSample> samples;
  /// Rate of the expert's control loop (rows are at this rate, minus mocap dropouts).
  double rate_hz = 0.0;
  /// Goal-directed: the goal was reached. Circle: the flight ended landed.
  bool completed = false;
  /// Whether the ground truth ever collided (Simulator status).
  bool collided = false;
  /// Smallest obstacle distance minus body radius along the flight (true state).
  double min_clearance_m = std::numeric_limits<double>::infinity();
  /// Circle: mean / max distance of the true position from the ideal circle during the laps.
  /// Goal-directed: mean / max distance from the planned reference during tracking.
  double mean_tracking_error_m = 0.0;
  double max_tracking_error_m = 0.0;
  /// Mean / max deviation of the true position from the time-indexed reference (all phases).
  double mean_reference_error_m = 0.0;
};

/// Writes the header and one row per sample in dvpf_io's demonstration CSV (its one writer:
/// io::kDemoCsvHeader, io::write_demo_row: t "%.9f", the rest "%.17g"), yaw wrapped to
/// [-pi, pi). The same samples always give the same bytes.
void write_demonstration_csv(const Demonstration& demo, std::ostream& out);
/// write_demonstration_csv into a file; throws SimError when it cannot be written.
void save_demonstration_csv(const Demonstration& demo, const std::filesystem::path& path);
/// Reads a demonstration CSV as written above (header io::kDemoCsvHeader checked, the rows as
/// they are: yaw not unwrapped, one row is enough; the learner reads with
/// io::read_demonstration_csv). Throws FileFormatError naming file and line.
std::vector<DemoSample> load_demonstration_csv(const std::filesystem::path& path);

}  // namespace dvpf::sim
