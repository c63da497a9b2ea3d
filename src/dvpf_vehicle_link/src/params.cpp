#include "dvpf/vehicle_link/params.hpp"

#include <array>
#include <cmath>
#include <set>
#include <sstream>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

#include "dvpf/io/yaml_reader.hpp"
#include "dvpf/node/node_support.hpp"
#include "dvpf/transport/topics.hpp"

namespace dvpf::vehicle_link {
namespace {

// The shared reader (messages "<source>: <path>: <problem>", thrown as ParamsError) plus the
// [x, y, z] vectors of the camera.
class Reader : public io::YamlReader {
 public:
  explicit Reader(std::string source)
      : io::YamlReader(std::move(source), io::throw_as<ParamsError>, io::NonScalarText::kKind) {}

  void get_vec3(const YAML::Node& map, const std::string& path, const char* key,
                Eigen::Vector3d* out) const {
    const YAML::Node n = map[key];
    if (!n) return;
    if (!n.IsSequence() || n.size() != 3) fail(join(path, key), "expected [x, y, z]");
    for (int i = 0; i < 3; ++i) {
      try {
        (*out)[i] = n[i].as<double>();
      } catch (const YAML::Exception&) {
        fail(join(path, key), "expected a number at index " + std::to_string(i));
      }
      if (!std::isfinite((*out)[i])) fail(join(path, key), "must be finite");
    }
  }
};

void require(bool ok, const std::string& field, double value, const char* rule) {
  if (ok) return;
  std::ostringstream out;
  out << field << " = " << value << ": must be " << rule;
  throw std::invalid_argument(out.str());
}

const char* start_name(StartMode m) {
  switch (m) {
    case StartMode::kHovering:
      return "hovering";
    case StartMode::kTakeoff:
      return "takeoff";
    case StartMode::kGround:
      return "ground";
  }
  return "hovering";
}

}  // namespace

sim::RgbdCameraParams VehicleLinkParams::default_camera() {
  sim::RgbdCameraParams c;
  c.express_in_world = true;
  return c;
}

void VehicleLinkParams::validate() const {
  require(time_scale > 0.0 && time_scale <= 100.0, "time_scale", time_scale, "in (0, 100]");
  require(step_period_s >= 1e-4 && step_period_s <= 0.05, "step_period_s", step_period_s,
          "in [0.0001, 0.05]");
  require(status_rate_hz >= 0.0 && status_rate_hz <= 1000.0, "rates.status_hz", status_rate_hz,
          "in [0, 1000]");
  require(camera_rate_hz >= 0.0 && camera_rate_hz <= 60.0, "rates.camera_hz", camera_rate_hz,
          "in [0, 60]");
  require(max_command_age_s >= 0.0 && max_command_age_s <= 60.0, "failsafe.max_command_age_s",
          max_command_age_s, "in [0, 60]");
  common.validate();
  if (common.use_sim_time) {
    throw std::invalid_argument(
        "use_sim_time: must be false: the vehicle link is a time source (its stamps are its "
        "backend's time), it cannot follow " +
        std::string(topics::kClock));
  }
  watchdog.validate();
  geofence.validate();
  operator_commands.validate();
  mocap.validate();
  camera.validate();
}

VehicleLinkParams parse_params(std::string_view yaml, const std::string& source,
                               const std::filesystem::path& base_dir, VehicleLinkParams p) {
  Reader r(source);
  const YAML::Node root = r.load(std::string(yaml));
  if (root.IsNull()) return p;  // empty file: defaults
  std::set<std::string> keys = node::YamlReader::common_keys();
  keys.insert({"world_file", "seed", "initial_pose", "start", "time_scale", "step_period_s",
               "rates", "limits", "failsafe", "geofence", "operator", "mocap", "camera"});
  r.check_keys(root, "", keys);
  node::YamlReader(source).get_common(root, &p.common);
  std::string world;
  if (root["world_file"]) {
    r.get(root, "", "world_file", &world);
    p.world_file = node::resolve_path(world, base_dir);
  }
  r.get(root, "", "seed", &p.seed, "an integer");
  if (const YAML::Node n = root["initial_pose"]) {
    r.check_keys(n, "initial_pose", {"x_m", "y_m", "z_m", "yaw_rad"});
    r.get(n, "initial_pose", "x_m", &p.initial_x_m);
    r.get(n, "initial_pose", "y_m", &p.initial_y_m);
    r.get(n, "initial_pose", "z_m", &p.initial_z_m);
    r.get(n, "initial_pose", "yaw_rad", &p.initial_yaw_rad);
  }
  if (root["start"]) {
    std::string s;
    r.get(root, "", "start", &s);
    if (s == "hovering")
      p.start = StartMode::kHovering;
    else if (s == "takeoff")
      p.start = StartMode::kTakeoff;
    else if (s == "ground")
      p.start = StartMode::kGround;
    else
      r.fail("start", "'" + s + "' is not one of hovering, takeoff, ground");
  }
  r.get(root, "", "time_scale", &p.time_scale);
  r.get(root, "", "step_period_s", &p.step_period_s);
  if (const YAML::Node n = root["rates"]) {
    r.check_keys(n, "rates", {"status_hz", "heartbeat_hz", "camera_hz"});
    if (n["heartbeat_hz"]) {
      r.fail("rates.heartbeat_hz", "moved to the top-level key heartbeat_hz (as every node's)");
    }
    r.get(n, "rates", "status_hz", &p.status_rate_hz);
    r.get(n, "rates", "camera_hz", &p.camera_rate_hz);
  }
  if (const YAML::Node n = root["limits"]) {
    r.check_keys(n, "limits",
                 {"max_speed_xy_mps", "max_speed_z_mps", "max_yaw_rate_radps", "saturation_bound"});
    r.get(n, "limits", "max_speed_xy_mps", &p.watchdog.max_speed_xy_mps);
    r.get(n, "limits", "max_speed_z_mps", &p.watchdog.max_speed_z_mps);
    r.get(n, "limits", "max_yaw_rate_radps", &p.watchdog.max_yaw_rate_radps);
    r.get(n, "limits", "saturation_bound", &p.watchdog.saturation_bound);
  }
  if (const YAML::Node n = root["failsafe"]) {
    r.check_keys(n, "failsafe", {"hold_after_s", "land_after_s", "max_command_age_s", "relaunch"});
    r.get(n, "failsafe", "max_command_age_s", &p.max_command_age_s);
    r.get(n, "failsafe", "hold_after_s", &p.watchdog.hold_after_s);
    r.get(n, "failsafe", "land_after_s", &p.watchdog.land_after_s);
    if (n["relaunch"]) {
      std::string s;
      r.get(n, "failsafe", "relaunch", &s);
      const std::optional<Relaunch> relaunch = parse_relaunch(s);
      if (!relaunch) r.fail("failsafe.relaunch", "'" + s + "' is not one of operator, command");
      p.watchdog.relaunch = *relaunch;  // fail() does not return
    }
  }
  if (const YAML::Node n = root["geofence"]) {
    r.check_keys(n, "geofence",
                 {"enabled", "min_m", "max_m", "approach_time_s", "breach_tolerance_m"});
    r.get(n, "geofence", "enabled", &p.geofence.enabled);
    if (static_cast<bool>(n["min_m"]) != static_cast<bool>(n["max_m"])) {
      r.fail("geofence", "give both min_m and max_m (or neither: the world's arena)");
    }
    if (n["min_m"]) {
      Eigen::Vector3d lo(p.geofence.min_m[0], p.geofence.min_m[1], p.geofence.min_m[2]);
      Eigen::Vector3d hi(p.geofence.max_m[0], p.geofence.max_m[1], p.geofence.max_m[2]);
      r.get_vec3(n, "geofence", "min_m", &lo);
      r.get_vec3(n, "geofence", "max_m", &hi);
      p.geofence.min_m = {lo.x(), lo.y(), lo.z()};
      p.geofence.max_m = {hi.x(), hi.y(), hi.z()};
      p.geofence_from_arena = false;
    }
    r.get(n, "geofence", "approach_time_s", &p.geofence.approach_time_s);
    r.get(n, "geofence", "breach_tolerance_m", &p.geofence.breach_tolerance_m);
  }
  if (const YAML::Node n = root["operator"]) {
    r.check_keys(n, "operator", {"max_height_m", "takeoff_speed_mps", "max_request_age_s"});
    r.get(n, "operator", "max_height_m", &p.operator_commands.max_height_m);
    r.get(n, "operator", "takeoff_speed_mps", &p.operator_commands.takeoff_speed_mps);
    r.get(n, "operator", "max_request_age_s", &p.operator_commands.max_request_age_s);
  }
  if (const YAML::Node n = root["mocap"]) {
    r.check_keys(n, "mocap",
                 {"rate_hz", "position_noise_std_m", "yaw_noise_std_rad", "dropout_probability",
                  "dropout_mean_length_samples"});
    r.get(n, "mocap", "rate_hz", &p.mocap.rate_hz);
    r.get(n, "mocap", "position_noise_std_m", &p.mocap.position_noise_std_m);
    r.get(n, "mocap", "yaw_noise_std_rad", &p.mocap.yaw_noise_std_rad);
    r.get(n, "mocap", "dropout_probability", &p.mocap.dropout_probability);
    r.get(n, "mocap", "dropout_mean_length_samples", &p.mocap.dropout_mean_length_samples);
  }
  if (const YAML::Node n = root["camera"]) {
    r.check_keys(n, "camera",
                 {"width_px", "height_px", "horizontal_fov_rad", "position_m", "target_m",
                  "express_in_world", "min_range_m", "max_range_m"});
    r.get(n, "camera", "width_px", &p.camera.width_px);
    r.get(n, "camera", "height_px", &p.camera.height_px);
    r.get(n, "camera", "horizontal_fov_rad", &p.camera.horizontal_fov_rad);
    r.get_vec3(n, "camera", "position_m", &p.camera.p_W_m);
    r.get_vec3(n, "camera", "target_m", &p.camera.target_W_m);
    r.get(n, "camera", "express_in_world", &p.camera.express_in_world);
    r.get(n, "camera", "min_range_m", &p.camera.min_range_m);
    r.get(n, "camera", "max_range_m", &p.camera.max_range_m);
  }
  try {
    p.validate();
  } catch (const std::exception& e) {
    throw ParamsError(source + ": " + e.what());
  }
  return p;
}

void apply_geofence_box(std::string_view text, const std::string& source,
                        VehicleLinkParams& params) {
  std::array<double, 6> v{};
  std::size_t count = 0;
  std::string item;
  std::istringstream in{std::string(text)};
  while (std::getline(in, item, ',')) {
    double x = 0.0;
    std::size_t used = 0;
    try {
      x = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    const bool blank_rest = item.find_first_not_of(" \t", used) == std::string::npos;
    if (used == 0 || !blank_rest || !std::isfinite(x) || count >= v.size()) {
      throw ParamsError(source + ": '" + std::string(text) +
                        "': expected six finite numbers x0,y0,z0,x1,y1,z1 (min, then max, m)");
    }
    v[count++] = x;
  }
  if (count != v.size()) {
    throw ParamsError(source + ": '" + std::string(text) +
                      "': expected six finite numbers x0,y0,z0,x1,y1,z1 (min, then max, m)");
  }
  GeofenceParams g = params.geofence;
  g.min_m = {v[0], v[1], v[2]};
  g.max_m = {v[3], v[4], v[5]};
  try {
    g.validate();
  } catch (const std::invalid_argument& e) {
    throw ParamsError(source + ": " + e.what());
  }
  params.geofence = g;
  params.geofence_from_arena = false;
}

VehicleLinkParams load_params(const std::filesystem::path& path, VehicleLinkParams base) {
  return parse_params(node::read_text_file(path), path.string(), path.parent_path(),
                      std::move(base));
}

std::string to_yaml(const VehicleLinkParams& p) {
  std::ostringstream o;
  o.precision(12);
  const auto v3 = [](const Eigen::Vector3d& v) {
    std::ostringstream s;
    s.precision(12);
    s << "[" << v.x() << ", " << v.y() << ", " << v.z() << "]";
    return s.str();
  };
  o << node::common_to_yaml(p.common) << "world_file: \"" << p.world_file.string() << "\"\n"
    << "seed: " << p.seed << "\n"
    << "initial_pose: {x_m: " << p.initial_x_m << ", y_m: " << p.initial_y_m
    << ", z_m: " << p.initial_z_m << ", yaw_rad: " << p.initial_yaw_rad << "}\n"
    << "start: " << start_name(p.start) << "\n"
    << "time_scale: " << p.time_scale << "\n"
    << "step_period_s: " << p.step_period_s << "\n"
    << "rates: {status_hz: " << p.status_rate_hz << ", camera_hz: " << p.camera_rate_hz << "}\n"
    << "limits: {max_speed_xy_mps: " << p.watchdog.max_speed_xy_mps
    << ", max_speed_z_mps: " << p.watchdog.max_speed_z_mps
    << ", max_yaw_rate_radps: " << p.watchdog.max_yaw_rate_radps
    << ", saturation_bound: " << p.watchdog.saturation_bound << "}\n"
    << "failsafe: {hold_after_s: " << p.watchdog.hold_after_s
    << ", land_after_s: " << p.watchdog.land_after_s
    << ", max_command_age_s: " << p.max_command_age_s
    << ", relaunch: " << to_string(p.watchdog.relaunch) << "}\n"
    << "geofence: {enabled: " << (p.geofence.enabled ? "true" : "false");
  if (!p.geofence_from_arena) {
    const auto a3 = [](const std::array<double, 3>& v) {
      std::ostringstream s;
      s.precision(12);
      s << "[" << v[0] << ", " << v[1] << ", " << v[2] << "]";
      return s.str();
    };
    o << ", min_m: " << a3(p.geofence.min_m) << ", max_m: " << a3(p.geofence.max_m);
  }
  o << ", approach_time_s: " << p.geofence.approach_time_s
    << ", breach_tolerance_m: " << p.geofence.breach_tolerance_m << "}\n"
    << "operator: {max_height_m: " << p.operator_commands.max_height_m
    << ", takeoff_speed_mps: " << p.operator_commands.takeoff_speed_mps
    << ", max_request_age_s: " << p.operator_commands.max_request_age_s << "}\n"
    << "mocap: {rate_hz: " << p.mocap.rate_hz
    << ", position_noise_std_m: " << p.mocap.position_noise_std_m
    << ", yaw_noise_std_rad: " << p.mocap.yaw_noise_std_rad
    << ", dropout_probability: " << p.mocap.dropout_probability
    << ", dropout_mean_length_samples: " << p.mocap.dropout_mean_length_samples << "}\n"
    << "camera: {width_px: " << p.camera.width_px << ", height_px: " << p.camera.height_px
    << ", horizontal_fov_rad: " << p.camera.horizontal_fov_rad
    << ", position_m: " << v3(p.camera.p_W_m) << ", target_m: " << v3(p.camera.target_W_m)
    << ", express_in_world: " << (p.camera.express_in_world ? "true" : "false")
    << ", min_range_m: " << p.camera.min_range_m << ", max_range_m: " << p.camera.max_range_m
    << "}\n";
  return o.str();
}

}  // namespace dvpf::vehicle_link
