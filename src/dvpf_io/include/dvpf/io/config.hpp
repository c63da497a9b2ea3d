// The DVPF YAML configuration: lattice, filter step, observation model and training options.
//
// Every key is optional; an absent key keeps its default (or the value of the `base` config
// passed in, so files can be layered). Unknown keys are rejected with the key path named.
// Schema (the defaults are in src/dvpf_io/config/dvpf_default.yaml, installed to
// share/dvpf_io/config/):
//
//   lattice:
//     x: {min_m: -2.5, max_m: 2.5, bins: 34}   # metric axes: bins points, both ends included
//     y: {min_m: -2.5, max_m: 2.5, bins: 34}
//     z: {min_m: 0.0, max_m: 2.0, bins: 21}
//     yaw_bins: 16                              # circular, points at -pi + k 2pi / yaw_bins
//   dt_s: 0.0625                  # filter / resampling step in seconds
//   observation:
//     sigma_fraction: 0.5         # observation std. dev. as a fraction of a cell: the BP
//                                 # filter of the Table 1 tracking run (metrics_options)
//   demonstrations:
//     command_sampling: zero_order_hold   # or step_average (see demonstration_csv.hpp)
//   training:                     # core::TransitionTrainOptions
//     optimizer: adam             # or sgd
//     epochs: 30
//     batch_size: 64
//     learning_rate: 0.05
//     lr_decay: 0.93              # learning rate multiplied by this after every epoch
//     seed: 1
//     init_stddev: 0.1
//     moment_weight: 5
//     speed_scaled: false         # speed-scaled kernels (core::speed_scaled_kernel)
//     min_speed_mps: 0.05         # skip near-zero actions (both below): see DvpfConfig
//     min_yaw_rate_radps: 0.05
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "dvpf/core/lattice.hpp"
#include "dvpf/core/transition_learner.hpp"
#include "dvpf/io/demonstration_csv.hpp"

namespace dvpf::io {

/// The DVPF default lattice: x, y over [-2.5, 2.5] m with 34 bins (0.152 m cells), z over
/// [0, 2] m with 21 bins (0.10 m cells), 16 yaw bins. z is finer than x, y on purpose: the
/// Table 1 expected velocity sum_j beta_j E[T_j] points along the executed velocity only when
/// the kernels' mean displacements *in cells* are similar on every axis, and demonstrated
/// vertical speeds are about half the horizontal ones (real flights: 2.4 m/s horizontal,
/// takeoff and landing well below 1 m/s). With core::LatticeSpec's 14 z bins (0.154 m) the
/// real-flight Table 1 drops to 0.923 (+z, -z about 0.39); with 21 bins it is 0.936.
core::LatticeSpec default_lattice_spec();

struct DvpfConfig {
  core::LatticeSpec lattice = default_lattice_spec();
  double dt_s = 0.0625;  ///< 16 Hz: 2.4 m/s moves about one 0.15 m cell per step
  double observation_sigma_fraction = 0.5;
  CommandSampling command_sampling = CommandSampling::kZeroOrderHold;
  core::TransitionTrainOptions training;
  /// Training skips steps whose action is near zero: translational speed below
  /// min_speed_mps AND |yaw rate| below min_yaw_rate_radps. Such steps (the vehicle resting on
  /// the floor, executed "velocity" = sensor noise) have no meaningful direction, and their
  /// L1-normalised noise would teach every kernel "this action does not move". 0 keeps all.
  double min_speed_mps = 0.05;
  double min_yaw_rate_radps = 0.05;

  CsvImportOptions csv_options() const { return {dt_s, command_sampling}; }
};

/// Parses YAML text over `base`. Throws IoError naming `source`, the line and the key path on
/// a syntax error, an unknown key, a value of the wrong type or an invalid value (for example
/// a lattice that core::Lattice rejects, dt_s <= 0, epochs < 0).
DvpfConfig parse_config(std::string_view yaml, const std::string& source,
                        const DvpfConfig& base = {});

/// Reads and parses a YAML file over `base`. Throws IoError.
DvpfConfig load_config(const std::filesystem::path& path, const DvpfConfig& base = {});

/// The config as YAML text in the schema above (parse_config(to_yaml(c)) == c).
std::string to_yaml(const DvpfConfig& config);

}  // namespace dvpf::io
