#include "dvpf/sim/params_io.hpp"

#include <fstream>
#include <map>
#include <sstream>

#include "dvpf/sim/error.hpp"
#include "yaml_util.hpp"

namespace dvpf::sim {
namespace {

using DoubleFields = std::map<std::string, double*>;
using IntFields = std::map<std::string, int*>;

DoubleFields vehicle_fields(QuadrotorParams& p) {
  return {{"mass_kg", &p.mass_kg},
          {"inertia_xx_kgm2", &p.inertia_diag_kgm2.x()},
          {"inertia_yy_kgm2", &p.inertia_diag_kgm2.y()},
          {"inertia_zz_kgm2", &p.inertia_diag_kgm2.z()},
          {"arm_length_m", &p.arm_length_m},
          {"thrust_coeff", &p.thrust_coeff},
          {"drag_torque_coeff", &p.drag_torque_coeff},
          {"motor_time_constant_s", &p.motor_time_constant_s},
          {"motor_speed_min_radps", &p.motor_speed_min_radps},
          {"motor_speed_max_radps", &p.motor_speed_max_radps},
          {"linear_drag_Ns_per_m", &p.linear_drag_Ns_per_m},
          {"quadratic_drag_Ns2_per_m2", &p.quadratic_drag_Ns2_per_m2},
          {"angular_drag_Nms", &p.angular_drag_Nms},
          {"gravity_mps2", &p.gravity_mps2},
          {"body_radius_m", &p.body_radius_m}};
}

DoubleFields controller_fields(ControllerParams& p) {
  return {{"position_gain_xy_1ps", &p.position_gain_xy_1ps},
          {"position_gain_z_1ps", &p.position_gain_z_1ps},
          {"velocity_gain_xy_1ps", &p.velocity_gain_xy_1ps},
          {"velocity_gain_z_1ps", &p.velocity_gain_z_1ps},
          {"velocity_integral_gain_1ps2", &p.velocity_integral_gain_1ps2},
          {"velocity_integral_limit_mps2", &p.velocity_integral_limit_mps2},
          {"attitude_gain_1ps", &p.attitude_gain_1ps},
          {"yaw_gain_1ps", &p.yaw_gain_1ps},
          {"rate_gain_1ps", &p.rate_gain_1ps},
          {"yaw_rate_gain_1ps", &p.yaw_rate_gain_1ps},
          {"max_tilt_rad", &p.max_tilt_rad},
          {"max_rate_radps", &p.max_rate_radps},
          {"max_yaw_rate_radps", &p.max_yaw_rate_radps},
          {"max_speed_xy_mps", &p.max_speed_xy_mps},
          {"max_speed_z_mps", &p.max_speed_z_mps},
          {"max_thrust_fraction", &p.max_thrust_fraction},
          {"idle_speed_fraction", &p.idle_speed_fraction},
          {"takeoff_altitude_m", &p.takeoff_altitude_m},
          {"takeoff_speed_mps", &p.takeoff_speed_mps},
          {"land_speed_mps", &p.land_speed_mps},
          {"command_timeout_s", &p.command_timeout_s}};
}

DoubleFields mocap_fields(MocapParams& p) {
  return {{"rate_hz", &p.rate_hz},
          {"position_noise_std_m", &p.position_noise_std_m},
          {"yaw_noise_std_rad", &p.yaw_noise_std_rad},
          {"dropout_probability", &p.dropout_probability},
          {"dropout_mean_length_samples", &p.dropout_mean_length_samples}};
}

void apply_section(const detail::YamlReader& r, const YAML::Node& node, const std::string& name,
                   const DoubleFields& doubles, const IntFields& ints) {
  if (!node) return;
  if (!node.IsMap()) r.fail(name, "expected a mapping");
  for (const auto& kv : node) {
    const std::string key = kv.first.Scalar();
    const std::string field = name + "." + key;
    if (auto it = doubles.find(key); it != doubles.end()) {
      *it->second = r.number(kv.second, field);
    } else if (auto jt = ints.find(key); jt != ints.end()) {
      const double v = r.number(kv.second, field);
      if (v != std::floor(v) || std::abs(v) > 1e9) r.fail(field, "expected an integer");
      *jt->second = static_cast<int>(v);
    } else {
      r.fail(field, "unknown key");
    }
  }
}

}  // namespace

void apply_params_yaml(std::string_view text, const std::string& source, DatasetOptions& o) {
  const detail::YamlReader r(source);
  YAML::Node root;
  try {
    root = YAML::Load(std::string(text));
  } catch (const YAML::ParserException& e) {
    throw FileFormatError(source + ": YAML syntax error at line " +
                          std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  if (!root || root.IsNull()) return;
  r.only_keys(root, "", {"vehicle", "controller", "mocap", "dataset"});
  DatasetOptions next = o;
  apply_section(r, root["vehicle"], "vehicle", vehicle_fields(next.vehicle), {});
  apply_section(r, root["controller"], "controller", controller_fields(next.controller), {});
  apply_section(r, root["mocap"], "mocap", mocap_fields(next.mocap), {});
  apply_section(r, root["dataset"], "dataset",
                {{"goal_rate_hz", &next.goal_rate_hz},
                 {"circle_rate_hz", &next.circle_rate_hz},
                 {"control_noise_std_mps", &next.control_noise_std_mps}},
                {{"goal_demos", &next.goal_demos},
                 {"circle_flights", &next.circle_flights},
                 {"noisy_every", &next.noisy_every},
                 {"min_goal_steps", &next.min_goal_steps},
                 {"max_goal_steps", &next.max_goal_steps},
                 {"min_circle_steps", &next.min_circle_steps},
                 {"max_circle_steps", &next.max_circle_steps}});
  try {
    next.validate();
  } catch (const FileFormatError&) {
    throw;
  } catch (const SimError& e) {
    throw FileFormatError(source + ": " + e.what());
  }
  o = next;
}

void apply_params_file(const std::filesystem::path& path, DatasetOptions& options) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileFormatError(path.string() + ": cannot open parameter file");
  std::ostringstream ss;
  ss << in.rdbuf();
  apply_params_yaml(ss.str(), path.string(), options);
}

}  // namespace dvpf::sim
