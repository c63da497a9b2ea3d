// YAML parameter files for the dvpf_sim executables.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "dvpf/sim/dataset.hpp"

namespace dvpf::sim {

/// Applies a parameter YAML document onto `options` (only the keys present change):
///   vehicle:    {mass_kg, arm_length_m, thrust_coeff, drag_torque_coeff, motor_time_constant_s,
///                motor_speed_max_radps, linear_drag_Ns_per_m, quadratic_drag_Ns2_per_m2, ...}
///   controller: {position_gain_xy_1ps, velocity_gain_xy_1ps, max_tilt_rad, ...}
///   mocap:      {rate_hz, position_noise_std_m, yaw_noise_std_rad, dropout_probability, ...}
///   dataset:    {goal_demos, circle_flights, goal_rate_hz, circle_rate_hz, noisy_every,
///                control_noise_std_mps, min_goal_steps, max_goal_steps, min_circle_steps,
///                max_circle_steps}
/// Every field of the named structs is accepted under its C++ name. Throws FileFormatError
/// "<source>: field '<section.key>': ..." for unknown keys or non-numbers, and the validation
/// error of the result.
void apply_params_yaml(std::string_view text, const std::string& source, DatasetOptions& options);

/// Reads a file and applies it (see apply_params_yaml).
void apply_params_file(const std::filesystem::path& path, DatasetOptions& options);

}  // namespace dvpf::sim
