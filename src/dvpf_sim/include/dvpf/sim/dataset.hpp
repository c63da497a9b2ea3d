// The paper's simulated demonstration sets, generated deterministically from one seed.
#pragma once

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "dvpf/sim/flight_controller.hpp"
#include "dvpf/sim/mocap.hpp"
#include "dvpf/sim/quadrotor_model.hpp"
#include "dvpf/sim/response_error.hpp"
#include "dvpf/sim/whole_flight_expert.hpp"
#include "dvpf/sim/world_generator.hpp"

namespace dvpf::sim {

struct DatasetOptions {
  std::uint64_t seed = 0;
  /// A quick set for tests: 3 goal-directed demos and 2 one-lap circle flights (one
  /// horizontal, one vertical with fans), no step-count bounds on circles.
  bool small = false;
  int goal_demos = 30;
  int circle_flights = 10;
  double goal_rate_hz = 50.0;
  double circle_rate_hz = 100.0;
  /// Every `noisy_every`-th goal demo (index % noisy_every == 0) has control noise.
  int noisy_every = 3;
  double control_noise_std_mps = 0.15;
  int min_goal_steps = 300;
  int max_goal_steps = 1200;
  int min_circle_steps = 2500;
  int max_circle_steps = 15000;
  QuadrotorParams vehicle;
  ControllerParams controller;
  MocapParams mocap;
  WorldGeneratorParams world_generator;
  /// Whole flights for transition learning (fly_whole_flight), flights_per_condition per
  /// named disturbance condition (disturbance_condition_names(); none by default, so the
  /// paper's sets above are unchanged). Written as demos/<condition>_NNN.csv, kind
  /// "whole_flight". The small set flies 2 per condition with a 15 s manoeuvre.
  std::vector<std::string> conditions;
  int flights_per_condition = 4;
  WholeFlightParams whole_flight;

  void validate() const;
};

/// One manifest entry.
struct DatasetEntry {
  std::string file;  // relative to the output folder
  std::string kind;  // "goal_directed" or "circle_horizontal" / "circle_vertical"
  std::uint64_t seed = 0;
  std::string world;  // world YAML, relative
  bool control_noise = false;
  bool fans = false;
  std::size_t steps = 0;
  double rate_hz = 0.0;
  double duration_s = 0.0;
  double mean_tracking_error_m = 0.0;
  double min_clearance_m = 0.0;
  /// Whole flights: the disturbance condition ("" for the paper's sets).
  std::string condition;
};

struct DatasetSummary {
  std::vector<DatasetEntry> entries;
  bool cancelled = false;
};

struct DatasetCallbacks {
  /// Called after each item: (items done, items total, file just written).
  std::function<void(int, int, const std::string&)> progress;
  /// Called for recoverable events (a world redrawn because no path existed, ...).
  std::function<void(const std::string&)> warn;
  /// Generation stops between simulation steps once this becomes true (manifest not written).
  const std::atomic<bool>* stop = nullptr;
};

/// Writes demos/<kind>_NNN.csv, worlds/<kind>_NNN.yaml and manifest.yaml under `out_dir`
/// (created if needed). The bytes depend only on the options. Throws SimError on I/O errors or
/// when an item cannot be produced within its attempt budget.
DatasetSummary generate_dataset(const DatasetOptions& options, const std::filesystem::path& out_dir,
                                const DatasetCallbacks& callbacks = {});

/// One whole flight (fly_whole_flight) under `condition` with the vehicle, controller, mocap
/// and whole-flight parameters of `options`, seeded by `seed` (take-off spot, heading,
/// manoeuvre, noise). What generate_dataset writes for its conditions, in memory.
Demonstration fly_condition_flight(const DatasetOptions& options,
                                   const DisturbanceCondition& condition, std::uint64_t seed,
                                   const std::atomic<bool>* stop = nullptr);

/// The manifest text for a summary (what generate_dataset writes to manifest.yaml).
std::string manifest_yaml(const DatasetOptions& options, const DatasetSummary& summary);

}  // namespace dvpf::sim
