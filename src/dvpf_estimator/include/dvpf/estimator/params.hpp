// Parameters of dvpf_perception and dvpf_belief_tracker, read from YAML (`--params FILE`).
// Every key is optional (defaults below and in config/*.yaml); unknown keys and wrong types
// are rejected with the key path named.
//
// Both:   node_name, frame_id, heartbeat_hz, dds: {vendor, domain_id}
//         config_file: ""   # dvpf_io DVPF config (lattice, dt_s); "" = the built-in defaults
// Perception:
//   max_points: 1000000     # larger clouds are rejected whole (counted)
//   min_points: 1           # voxels with fewer points are left out
//   points_for_full: 4      # points for occupancy 1
// Belief tracker:
//   model_file: ""          # DVPF-TRANSITION used until a TransitionModel message arrives
//   nominal_move_probability: 0.6   # the model when there is no file (core/nominal_model.hpp)
//   wait_for_model: false   # true: no belief until a model file or message
//   publish_estimate: true  # msg::Odometry of the belief mean on topics::kEstimate
//   tracker: {observation_cell_fraction: 0.35, gate_sigma: 5.0, prune_threshold: 1e-10,
//             command_timeout_s: 0.5, max_gap_s: 1.0}
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "dvpf/core/belief_tracker.hpp"
#include "dvpf/core/lattice.hpp"
#include "dvpf/estimator/voxelizer.hpp"
#include "dvpf/node/node_support.hpp"

namespace dvpf::estimator {

struct PerceptionParams {
  node::CommonParams common = node::CommonParams::named("perception");
  std::filesystem::path config_file;
  core::LatticeSpec lattice;  ///< from config_file (dvpf_io defaults when empty)
  VoxelizerOptions voxelizer;
};

struct BeliefTrackerParams {
  node::CommonParams common = node::CommonParams::named("belief_tracker");
  std::filesystem::path config_file;
  core::LatticeSpec lattice;  ///< from config_file
  double dt_s = 0.0625;       ///< from config_file
  std::filesystem::path model_file;
  double nominal_move_probability = 0.6;
  bool wait_for_model = false;
  bool publish_estimate = true;
  core::BeliefTracker::Options tracker;
};

/// Parse YAML text (paths relative to base_dir); throw ParamsError.
PerceptionParams parse_perception_params(std::string_view yaml, const std::string& source,
                                         const std::filesystem::path& base_dir);
BeliefTrackerParams parse_belief_tracker_params(std::string_view yaml, const std::string& source,
                                                const std::filesystem::path& base_dir);
/// Load a file ("" = defaults).
PerceptionParams load_perception_params(const std::filesystem::path& path);
BeliefTrackerParams load_belief_tracker_params(const std::filesystem::path& path);

std::string to_yaml(const PerceptionParams& p);
std::string to_yaml(const BeliefTrackerParams& p);

}  // namespace dvpf::estimator
