// The DVPF-POLICY file: a learned policy pair (DVPF and the vanilla QMDP-RCNN baseline) with
// everything needed to run or evaluate it without any other file.
//
// A section file (see section_file.hpp) with magic "DVPF-POLICY", version 1. One file holds
// BOTH policies, learned on the same demonstrations with the same transition model: DVPF
// (soft targets, continuous field) and vanilla (one-hot targets, discrete states, argmax).
// N = lattice size (core::Lattice::size(), x innermost); R and Q action-major, element
// (s, a) at a * N + s, as core::ValueIteration stores them.
//
//   | section          | dtype | dims    | content                                              |
//   |------------------|-------|---------|------------------------------------------------------|
//   | `lattice_bounds` | f64   | [3, 2]  | (min_m, max_m) of x, y, z (as DVPF-TRANSITION)        |
//   | `lattice_bins`   | i64   | [4]     | bins of x, y, z and yaw_bins                         |
//   | `dt_s`           | f64   | [1]     | filter / planning step in seconds (> 0)              |
//   | `action_scale`   | f64   | [4]     | nominal speeds vx_mps, vy_mps, vz_mps, yaw_rate_radps|
//   | `logits`         | f64   | [8, 81] | transition logits, as DVPF-TRANSITION                |
//   | `gamma`          | f64   | [1]     | discount of value iteration, [0, 1)                  |
//   | `policy_options` | f64   | [5]     | temperature (> 0), min_direction_l1 (>= 0),          |
//   |                  |       |         | normalise_direction (0/1), vanilla_scaled_speed,     |
//   |                  |       |         | vanilla_nearest_cell (0/1): core::PolicyOptions      |
//   | `vehicle_limits` | f64   | [4]     | optional: max_speed_xy_mps, max_speed_z_mps,         |
//   |                  |       |         | max_yaw_rate_radps, max_accel_mps2 (>= 0, 0: none):  |
//   |                  |       |         | core::PolicyOptions::limits; absent = no limits      |
//   | `speed_model`    | f64   | [2]     | global_mean (scaled L1 speed, >= 0), prior_weight >0 |
//   | `speed_weight`   | f64   | [N]     | core::SpeedModel::weight (>= 0)                      |
//   | `speed_weighted` | f64   | [N]     | core::SpeedModel::weighted_speed (>= 0)              |
//   | `dvpf_R`         | f32   | [8, N]  | DVPF reward R(s, a), dimensionless                   |
//   | `dvpf_Q`         | f32   | [8, N]  | DVPF Q(s, a) = R + gamma T V                          |
//   | `dvpf_V`         | f32   | [N]     | DVPF V(s) = max_a Q(s, a)                             |
//   | `vanilla_R`      | f32   | [8, N]  | vanilla baseline R                                   |
//   | `vanilla_Q`      | f32   | [8, N]  | vanilla baseline Q                                   |
//   | `vanilla_V`      | f32   | [N]     | vanilla baseline V                                   |
//
// The transition part (lattice, dt_s, action_scale, logits) is the DVPF-TRANSITION schema, so
// the transition model the policy was planned with travels with it (evaluate and the planner
// need nothing else). The speed model and the policy options are shared by both kinds (the
// vanilla field uses the speed model only when vanilla_scaled_speed <= 0).
// A version-1 fixture lives in src/dvpf_io/test/fixtures/policy_v1.dvpf.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "dvpf/core/qmdp_policy.hpp"
#include "dvpf/core/transition_model.hpp"

namespace dvpf::io {

inline constexpr std::string_view kPolicyMagic = "DVPF-POLICY";
inline constexpr std::uint32_t kPolicyVersion = 1;

/// R, Q and V of one learned policy. reward and q: 8 * N, action-major; value: N.
struct PolicyTables {
  std::vector<float> reward;
  std::vector<float> q;
  std::vector<float> value;
};

/// A core::SpeedModel as stored (core::SpeedModel::from_parts rebuilds it).
struct SpeedModelParts {
  std::vector<double> weight;          ///< N, >= 0
  std::vector<double> weighted_speed;  ///< N, >= 0
  double global_mean = 0.0;            ///< scaled L1 speed, >= 0
  double prior_weight = 1.0;           ///< > 0

  static SpeedModelParts from(const core::SpeedModel& model);
};

/// The content of a DVPF-POLICY file.
struct PolicyBundle {
  /// Lattice, dt_s, action scale and the transition model the policies were planned with.
  core::DynamicsModel dynamics;
  double gamma = 0.95;
  /// Run-time options of both fields (temperature = the softmax temperature of training).
  core::PolicyOptions options;
  SpeedModelParts speed;
  PolicyTables dvpf;
  PolicyTables vanilla;

  const PolicyTables& tables(core::PolicyKind kind) const {
    return kind == core::PolicyKind::kDvpf ? dvpf : vanilla;
  }
  /// Throws std::invalid_argument when the parts do not fit the lattice.
  core::SpeedModel speed_model() const;
  /// The velocity policy of one kind (copies Q). Throws std::invalid_argument on bad parts.
  core::VectorPolicyField field(core::PolicyKind kind) const;
  /// Throws std::invalid_argument naming the first inconsistency (sizes against the lattice,
  /// non-finite values, options out of range, a lattice or scale the core rejects).
  void validate() const;
};

/// Encodes a bundle as DVPF-POLICY version 1 bytes. Throws std::invalid_argument when
/// bundle.validate() fails.
std::string encode_policy(const PolicyBundle& bundle);
/// Decodes DVPF-POLICY bytes. Throws IoError naming `source` on a wrong magic (e.g. a
/// DVPF-TRANSITION file given as a policy), an unsupported version, truncation, checksum
/// mismatches, missing sections, a table whose size does not match the lattice (naming the
/// section, its dims and the lattice), non-finite values or out-of-range options.
PolicyBundle decode_policy(std::string_view bytes, const std::string& source);

/// Writes atomically (temporary file + rename). Throws IoError (write) or
/// std::invalid_argument (bad bundle).
void save_policy(const std::filesystem::path& path, const PolicyBundle& bundle);
/// Throws IoError naming the file.
PolicyBundle load_policy(const std::filesystem::path& path);

/// "34x34x21x16" for error messages.
std::string lattice_shape(const core::LatticeSpec& spec);

}  // namespace dvpf::io
