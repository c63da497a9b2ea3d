// Parameters of dvpf_planner, read from YAML (`--params FILE`); every key optional (defaults
// below and in config/planner.yaml), unknown keys and wrong types rejected with the key path.
//
//   node_name: planner, frame_id: world, heartbeat_hz: 1.0, dds: {vendor, domain_id}
//   mode: dvpf                # dvpf | vanilla | expert
//   input: auto               # belief | pose | auto (belief for dvpf/vanilla, pose for expert)
//   control_rate_hz: 50.0     # at most this many commands per second; faster inputs skipped
//   demo_file: ""             # expert: write the flown demonstration (CSV) here
//   field_cache: ""           # dvpf / vanilla: keep the field in use here and fly it after a
//                             # restart until the learner publishes one (field_cache.hpp)
//   field_update: immediate   # immediate | safe_moment | operator (field_update.hpp)
//   field_check: {lattice: null, require_limits: true, require_provenance: true}
//                             # lattice: null (any valid) or {x: [min_m, max_m, bins], y: [...],
//                             # z: [...], yaw_bins: N}: the only lattice a field may have
//   policy: {temperature: 1.0, min_direction_l1: 0.001, vanilla_scaled_speed: 1.0,
//            dt_s: 0.0625, speed_prior_weight: 1.0, fallback_scaled_speed: 1.0}
//   limits: {max_speed_xy_mps: 0.0, max_speed_z_mps: 0.0, max_yaw_rate_radps: 0.0,
//            max_accel_mps2: 0.0, from_vehicle: true}   # 0 = none; commands are shaped to
//            # them; from_vehicle: the limits the vehicle advertises in dvpf/vehicle/status
//            # replace these as soon as a status arrives
//   input_gate: {max_stamp_jump_s: 5.0, confirm_after: 8}   # input_gate.hpp
//   expert: {plane: horizontal, center_m: [-0.1, -0.1, 0.77], radius_m: 1.75, speed_mps: 1.4,
//            laps: 2, clockwise: true, yaw: tangent, fixed_yaw_rad: 0.0, climb_speed_mps: 0.5,
//            position_gain_1ps: 1.5, lookahead_s: 0.2, yaw_gain_1ps: 2.0, max_speed_mps: 2.0,
//            skip_takeoff: true, land_at_end: true}
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "dvpf/node/node_support.hpp"
#include "dvpf/planner/field_update.hpp"
#include "dvpf/planner/planner.hpp"

namespace dvpf::planner {

enum class PlannerInput { kBelief, kPose };

struct PlannerParams {
  node::CommonParams common = node::CommonParams::named("planner");
  PlannerOptions planner;
  PlannerInput input = PlannerInput::kBelief;
  double control_rate_hz = 50.0;
  std::filesystem::path demo_file;
  /// Empty: none. Otherwise every accepted field is saved there, and at start a field found
  /// there flies until one arrives over DDS.
  std::filesystem::path field_cache;
  /// Take the limits from the vehicle's status (they replace planner.limits).
  bool limits_from_vehicle = true;
  /// When a checked field replaces the flying one (field_update.hpp).
  FieldUpdate field_update = FieldUpdate::kImmediate;
  /// What a field must pass before it may fly (field_update.hpp).
  FieldCheckOptions field_check;
};

/// Throws node::ParamsError.
PlannerParams parse_planner_params(std::string_view yaml, const std::string& source,
                                   const std::filesystem::path& base_dir);
/// "" = defaults.
PlannerParams load_planner_params(const std::filesystem::path& path);
std::string to_yaml(const PlannerParams& p);

}  // namespace dvpf::planner
