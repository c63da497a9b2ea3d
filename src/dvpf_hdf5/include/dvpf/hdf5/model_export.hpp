// HDF5 export of DVPF models, for readers that do not have this repository (Python + h5py,
// MATLAB, Julia). The DVPF-TRANSITION / DVPF-POLICY section files stay the format DVPF reads;
// this is a one-way export with names, shapes and units on every dataset.
//
// Layout (every dataset has string attributes `units` and `description`; arrays are C order):
//
//   /                     attrs: format = "dvpf-model-hdf5", format_version = 1,
//                                kind = "transition" | "policy", source = input path
//   /lattice/x_m, y_m, z_m     [nx], [ny], [nz]   lattice point coordinates (m)
//   /lattice/yaw_rad           [nyaw]             -pi + k 2pi / nyaw (rad), circular
//   /lattice/shape             [4]                nyaw, nz, ny, nx: the shape of every
//                                                 per-cell array below (x innermost)
//   /transition/dt_s           scalar             filter step (s)
//   /transition/action_scale   [4]                vx_mps, vy_mps, vz_mps, yaw_rate_radps
//   /transition/actions        [8] strings        +x -x +y -y +z -z +yaw -yaw
//   /transition/kernels        [8, 3, 3, 3, 3]    p(offset | action); axes action, dyaw, dz,
//                                                 dy, dx (offset -1, 0, +1 cells); sums to 1
//   /transition/logits         [8, 3, 3, 3, 3]    the softmax logits the kernels come from
//   policy files also:
//   /policy/gamma              scalar             value-iteration discount
//   /policy/temperature, min_direction_l1, normalise_direction, vanilla_scaled_speed,
//           vanilla_nearest_cell   scalars        core::PolicyOptions
//   /policy/max_speed_xy_mps (m/s), max_speed_z_mps (m/s), max_yaw_rate_radps (rad/s)
//                              scalars            PolicyOptions::limits (0: none)
//   /dvpf/R, /dvpf/Q           [8, nyaw, nz, ny, nx]   reward and Q (dimensionless)
//   /dvpf/V                    [nyaw, nz, ny, nx]      V = max_a Q
//   /vanilla/R, Q, V           the same for the vanilla QMDP-RCNN baseline
//   /speed_model/weight, weighted_speed  [nyaw, nz, ny, nx]
//   /speed_model/global_mean, prior_weight  scalars (scaled L1 speed: multiply a unit
//                                            direction by action_scale per axis for m/s)
#pragma once

#include <filesystem>
#include <string>

#include "dvpf/core/transition_model.hpp"
#include "dvpf/io/policy_file.hpp"

namespace dvpf::hdf5 {

inline constexpr int kFormatVersion = 1;

/// Writes a transition model as HDF5 (atomically: "<out>.tmp", then renamed). `source` is
/// stored as the provenance attribute. Throws io::IoError naming `out` on any HDF5 failure.
void export_transition(const core::DynamicsModel& model, const std::filesystem::path& out,
                       const std::string& source);

/// Writes a policy bundle (its transition model included) as HDF5. Throws io::IoError naming
/// `out` on any HDF5 failure, std::invalid_argument when the bundle is inconsistent.
void export_policy(const io::PolicyBundle& bundle, const std::filesystem::path& out,
                   const std::string& source);

/// Reads a DVPF-TRANSITION or DVPF-POLICY file (by its magic) and exports it. Returns "transition"
/// or "policy". Throws io::IoError naming the file that could not be read or written.
std::string export_model_file(const std::filesystem::path& in, const std::filesystem::path& out);

}  // namespace dvpf::hdf5
