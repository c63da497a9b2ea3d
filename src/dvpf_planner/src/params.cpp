#include "dvpf/planner/params.hpp"

#include <sstream>
#include <stdexcept>

namespace dvpf::planner {

using node::ParamsError;
using node::YamlReader;

PlannerParams parse_planner_params(std::string_view yaml, const std::string& source,
                                   const std::filesystem::path& base_dir) {
  PlannerParams p;
  const YamlReader r(source);
  const YAML::Node root = r.load(std::string(yaml));
  std::string mode = "dvpf";
  std::string input = "auto";
  std::string demo;
  std::string cache;
  std::string update = "immediate";
  if (!root.IsNull()) {
    auto keys = YamlReader::common_keys();
    keys.insert({"mode", "input", "control_rate_hz", "demo_file", "field_cache", "policy", "expert",
                 "limits", "input_gate", "field_update", "field_check"});
    r.check_keys(root, "", keys);
    r.get_common(root, &p.common);
    r.get(root, "", "mode", &mode);
    r.get(root, "", "input", &input);
    r.get(root, "", "control_rate_hz", &p.control_rate_hz);
    r.get(root, "", "demo_file", &demo);
    r.get(root, "", "field_cache", &cache);
    r.get(root, "", "field_update", &update);
    if (const YAML::Node n = root["field_check"]) {
      r.check_keys(n, "field_check", {"lattice", "require_limits", "require_provenance"});
      FieldCheckOptions& fc = p.field_check;
      r.get(n, "field_check", "require_limits", &fc.require_limits);
      r.get(n, "field_check", "require_provenance", &fc.require_provenance);
      if (const YAML::Node l = n["lattice"]; l && !l.IsNull()) {
        r.check_keys(l, "field_check.lattice", {"x", "y", "z", "yaw_bins"});
        core::LatticeSpec spec;
        const auto axis = [&](const char* name, core::AxisSpec* a) {
          const std::string key = std::string("field_check.lattice.") + name;
          const YAML::Node v = l[name];
          if (!v || !v.IsSequence() || v.size() != 3) r.fail(key, "expected [min_m, max_m, bins]");
          try {
            a->min_m = v[0].as<double>();
            a->max_m = v[1].as<double>();
            a->bins = v[2].as<int>();
          } catch (const YAML::Exception&) {
            r.fail(key, "expected [min_m, max_m, bins] (numbers, bins an integer)");
          }
        };
        axis("x", &spec.x);
        axis("y", &spec.y);
        axis("z", &spec.z);
        if (!l["yaw_bins"]) r.fail("field_check.lattice.yaw_bins", "missing");
        r.get(l, "field_check.lattice", "yaw_bins", &spec.yaw_bins);
        try {
          (void)core::Lattice(spec);
        } catch (const std::invalid_argument& e) {
          r.fail("field_check.lattice", e.what());
        }
        fc.lattice = spec;
      }
    }
    if (const YAML::Node n = root["limits"]) {
      r.check_keys(n, "limits",
                   {"max_speed_xy_mps", "max_speed_z_mps", "max_yaw_rate_radps", "max_accel_mps2",
                    "from_vehicle"});
      core::VehicleLimits& l = p.planner.limits;
      r.get(n, "limits", "max_speed_xy_mps", &l.max_speed_xy_mps);
      r.get(n, "limits", "max_speed_z_mps", &l.max_speed_z_mps);
      r.get(n, "limits", "max_yaw_rate_radps", &l.max_yaw_rate_radps);
      r.get(n, "limits", "max_accel_mps2", &l.max_accel_mps2);
      r.get(n, "limits", "from_vehicle", &p.limits_from_vehicle);
    }
    if (const YAML::Node n = root["input_gate"]) {
      r.check_keys(n, "input_gate", {"max_stamp_jump_s", "confirm_after"});
      InputGateOptions& g = p.planner.input_gate;
      r.get(n, "input_gate", "max_stamp_jump_s", &g.max_stamp_jump_s);
      int confirm = static_cast<int>(g.confirm_after);
      r.get(n, "input_gate", "confirm_after", &confirm);
      if (confirm < 1 || confirm > 100000) {
        r.fail("input_gate.confirm_after", "must be in [1, 100000]");
      }
      g.confirm_after = static_cast<std::uint32_t>(confirm);
    }
    if (const YAML::Node n = root["policy"]) {
      r.check_keys(n, "policy",
                   {"temperature", "min_direction_l1", "vanilla_scaled_speed", "dt_s",
                    "speed_prior_weight", "fallback_scaled_speed"});
      PlannerOptions& o = p.planner;
      r.get(n, "policy", "temperature", &o.temperature);
      r.get(n, "policy", "min_direction_l1", &o.min_direction_l1);
      r.get(n, "policy", "vanilla_scaled_speed", &o.vanilla_scaled_speed);
      r.get(n, "policy", "dt_s", &o.dt_s);
      r.get(n, "policy", "speed_prior_weight", &o.speed_prior_weight);
      r.get(n, "policy", "fallback_scaled_speed", &o.fallback_scaled_speed);
    }
    if (const YAML::Node n = root["expert"]) {
      r.check_keys(n, "expert",
                   {"plane", "center_m", "radius_m", "speed_mps", "laps", "clockwise", "yaw",
                    "fixed_yaw_rad", "climb_speed_mps", "position_gain_1ps", "lookahead_s",
                    "yaw_gain_1ps", "max_speed_mps", "skip_takeoff", "land_at_end"});
      CircleExpertOptions& e = p.planner.expert;
      std::string plane = e.vertical ? "vertical" : "horizontal";
      std::string yaw = e.tangent_yaw ? "tangent" : "fixed";
      r.get(n, "expert", "plane", &plane);
      r.get(n, "expert", "yaw", &yaw);
      if (plane != "horizontal" && plane != "vertical") {
        r.fail("expert.plane", "'" + plane + "' is not horizontal or vertical");
      }
      if (yaw != "tangent" && yaw != "fixed")
        r.fail("expert.yaw", "'" + yaw + "' is not tangent or fixed");
      e.vertical = plane == "vertical";
      e.tangent_yaw = yaw == "tangent";
      if (const YAML::Node c = n["center_m"]) {
        if (!c.IsSequence() || c.size() != 3) r.fail("expert.center_m", "expected [x, y, z]");
        for (std::size_t i = 0; i < 3; ++i) {
          try {
            e.center_m[i] = c[i].as<double>();
          } catch (const YAML::Exception&) {
            r.fail("expert.center_m", "expected a number at index " + std::to_string(i));
          }
        }
      }
      r.get(n, "expert", "radius_m", &e.radius_m);
      r.get(n, "expert", "speed_mps", &e.speed_mps);
      r.get(n, "expert", "laps", &e.laps);
      r.get(n, "expert", "clockwise", &e.clockwise);
      r.get(n, "expert", "fixed_yaw_rad", &e.fixed_yaw_rad);
      r.get(n, "expert", "climb_speed_mps", &e.climb_speed_mps);
      r.get(n, "expert", "position_gain_1ps", &e.position_gain_1ps);
      r.get(n, "expert", "lookahead_s", &e.lookahead_s);
      r.get(n, "expert", "yaw_gain_1ps", &e.yaw_gain_1ps);
      r.get(n, "expert", "max_speed_mps", &e.max_speed_mps);
      r.get(n, "expert", "skip_takeoff", &e.skip_takeoff);
      r.get(n, "expert", "land_at_end", &e.land_at_end);
    }
  }
  try {
    p.field_update = parse_field_update(update);
  } catch (const std::invalid_argument& e) {
    r.fail("field_update", e.what());
  }
  try {
    p.planner.mode = parse_mode(mode);
  } catch (const std::invalid_argument& e) {
    r.fail("mode", e.what());
  }
  if (input == "auto") {
    p.input = p.planner.mode == PlannerMode::kExpert ? PlannerInput::kPose : PlannerInput::kBelief;
  } else if (input == "belief") {
    p.input = PlannerInput::kBelief;
  } else if (input == "pose") {
    p.input = PlannerInput::kPose;
  } else {
    r.fail("input", "'" + input + "' is not belief, pose or auto");
  }
  if (!(p.control_rate_hz > 0.0 && p.control_rate_hz <= 1000.0)) {
    r.fail("control_rate_hz", "must be in (0, 1000]");
  }
  p.demo_file = node::resolve_path(demo, base_dir);
  p.field_cache = node::resolve_path(cache, base_dir);
  try {
    p.common.validate();
    Planner check(p.planner);  // validates the options (and the expert's)
  } catch (const std::exception& e) {
    throw ParamsError(source + ": " + e.what());
  }
  return p;
}

PlannerParams load_planner_params(const std::filesystem::path& path) {
  if (path.empty()) return parse_planner_params("", "<defaults>", ".");
  return parse_planner_params(node::read_text_file(path), path.string(), path.parent_path());
}

std::string to_yaml(const PlannerParams& p) {
  const PlannerOptions& o = p.planner;
  const CircleExpertOptions& e = o.expert;
  std::ostringstream s;
  s.precision(12);
  s << node::common_to_yaml(p.common) << "mode: " << to_string(o.mode) << "\n"
    << "input: " << (p.input == PlannerInput::kPose ? "pose" : "belief") << "\n"
    << "control_rate_hz: " << p.control_rate_hz << "\n"
    << "demo_file: \"" << p.demo_file.string() << "\"\n"
    << "field_cache: \"" << p.field_cache.string() << "\"\n"
    << "field_update: " << to_string(p.field_update) << "\n"
    << "field_check: {lattice: ";
  if (const auto& l = p.field_check.lattice) {
    s << "{x: [" << l->x.min_m << ", " << l->x.max_m << ", " << l->x.bins << "], y: [" << l->y.min_m
      << ", " << l->y.max_m << ", " << l->y.bins << "], z: [" << l->z.min_m << ", " << l->z.max_m
      << ", " << l->z.bins << "], yaw_bins: " << l->yaw_bins << "}";
  } else {
    s << "null";
  }
  s << ", require_limits: " << (p.field_check.require_limits ? "true" : "false")
    << ", require_provenance: " << (p.field_check.require_provenance ? "true" : "false") << "}\n"
    << "policy: {temperature: " << o.temperature << ", min_direction_l1: " << o.min_direction_l1
    << ", vanilla_scaled_speed: " << o.vanilla_scaled_speed << ", dt_s: " << o.dt_s
    << ", speed_prior_weight: " << o.speed_prior_weight
    << ", fallback_scaled_speed: " << o.fallback_scaled_speed << "}\n"
    << "limits: {max_speed_xy_mps: " << o.limits.max_speed_xy_mps
    << ", max_speed_z_mps: " << o.limits.max_speed_z_mps
    << ", max_yaw_rate_radps: " << o.limits.max_yaw_rate_radps
    << ", max_accel_mps2: " << o.limits.max_accel_mps2
    << ", from_vehicle: " << (p.limits_from_vehicle ? "true" : "false") << "}\n"
    << "input_gate: {max_stamp_jump_s: " << o.input_gate.max_stamp_jump_s
    << ", confirm_after: " << o.input_gate.confirm_after << "}\n"
    << "expert: {plane: " << (e.vertical ? "vertical" : "horizontal") << ", center_m: ["
    << e.center_m[0] << ", " << e.center_m[1] << ", " << e.center_m[2]
    << "], radius_m: " << e.radius_m << ", speed_mps: " << e.speed_mps << ", laps: " << e.laps
    << ", clockwise: " << (e.clockwise ? "true" : "false")
    << ", yaw: " << (e.tangent_yaw ? "tangent" : "fixed") << ", fixed_yaw_rad: " << e.fixed_yaw_rad
    << ", climb_speed_mps: " << e.climb_speed_mps << ", position_gain_1ps: " << e.position_gain_1ps
    << ", lookahead_s: " << e.lookahead_s << ", yaw_gain_1ps: " << e.yaw_gain_1ps
    << ", max_speed_mps: " << e.max_speed_mps
    << ", skip_takeoff: " << (e.skip_takeoff ? "true" : "false")
    << ", land_at_end: " << (e.land_at_end ? "true" : "false") << "}\n";
  return s.str();
}

}  // namespace dvpf::planner
