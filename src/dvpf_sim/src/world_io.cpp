#include "dvpf/sim/world_io.hpp"

#include <cstdio>
#include <fstream>
#include <sstream>

#include "dvpf/sim/error.hpp"
#include "yaml_util.hpp"

namespace dvpf::sim {
namespace {

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.6f", v);
  return buf;
}

template <typename Vec>
std::string list(const Vec& v) {
  std::string s = "[";
  for (int i = 0; i < v.size(); ++i) {
    if (i) s += ", ";
    s += num(v(i));
  }
  return s + "]";
}

std::string color(const Color& c) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "[%d, %d, %d]", c.r, c.g, c.b);
  return buf;
}

Color read_color(const detail::YamlReader& r, const YAML::Node& node, const std::string& field,
                 Color fallback) {
  if (!node) return fallback;
  const Eigen::Vector3d v = r.vec<3>(node, field);
  for (int i = 0; i < 3; ++i) {
    if (v(i) < 0.0 || v(i) > 255.0 || v(i) != std::floor(v(i))) {
      r.fail(field + "[" + std::to_string(i) + "]", "expected an integer in [0, 255]");
    }
  }
  return Color{static_cast<std::uint8_t>(v(0)), static_cast<std::uint8_t>(v(1)),
               static_cast<std::uint8_t>(v(2))};
}

}  // namespace

std::string world_to_yaml(const World& w) {
  std::ostringstream os;
  os << "# DVPF world file (dvpf_sim)\n";
  os << "name: \"" << w.name << "\"\n";
  os << "arena: {min_m: " << list(w.arena.min_m) << ", max_m: " << list(w.arena.max_m) << "}\n";
  if (w.start_m) os << "start_m: " << list(*w.start_m) << "\n";
  if (w.goal) {
    os << "goal: {center_m: " << list(w.goal->center_m) << ", radius_m: " << num(w.goal->radius_m)
       << ", color: " << color(w.goal->color) << "}\n";
  }
  os << "cylinders:" << (w.cylinders.empty() ? " []" : "") << "\n";
  for (const auto& c : w.cylinders) {
    os << "  - {center_xy_m: " << list(c.center_xy_m) << ", radius_m: " << num(c.radius_m)
       << ", z_min_m: " << num(c.z_min_m) << ", z_max_m: " << num(c.z_max_m)
       << ", color: " << color(c.color) << "}\n";
  }
  os << "cuboids:" << (w.cuboids.empty() ? " []" : "") << "\n";
  for (const auto& b : w.cuboids) {
    os << "  - {center_m: " << list(b.center_m) << ", half_extent_m: " << list(b.half_extent_m)
       << ", color: " << color(b.color) << "}\n";
  }
  os << "fans:" << (w.fans.empty() ? " []" : "") << "\n";
  for (const auto& f : w.fans) {
    os << "  - {position_m: " << list(f.p_W_m) << ", direction: " << list(f.direction_W)
       << ", speed_mps: " << num(f.speed_mps) << ", nozzle_radius_m: " << num(f.nozzle_radius_m)
       << ", spread_rad: " << num(f.spread_rad) << ", range_m: " << num(f.range_m)
       << ", gust_std_fraction: " << num(f.gust_std_fraction)
       << ", gust_time_constant_s: " << num(f.gust_time_constant_s) << "}\n";
  }
  return os.str();
}

World world_from_yaml(std::string_view text, const std::string& source) {
  const detail::YamlReader r(source);
  YAML::Node root;
  try {
    root = YAML::Load(std::string(text));
  } catch (const YAML::ParserException& e) {
    throw FileFormatError(source + ": YAML syntax error at line " +
                          std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  if (!root || root.IsNull()) throw FileFormatError(source + ": empty world file");
  r.only_keys(root, "", {"name", "arena", "start_m", "goal", "cylinders", "cuboids", "fans"});
  World w;
  if (root["name"]) w.name = r.text(root["name"], "name");
  const YAML::Node arena = root["arena"];
  if (!arena) r.fail("arena", "missing");
  r.only_keys(arena, "arena", {"min_m", "max_m"});
  w.arena.min_m = r.vec<3>(arena["min_m"], "arena.min_m");
  w.arena.max_m = r.vec<3>(arena["max_m"], "arena.max_m");
  if (root["start_m"]) w.start_m = r.vec<3>(root["start_m"], "start_m");
  if (const YAML::Node g = root["goal"]) {
    r.only_keys(g, "goal", {"center_m", "radius_m", "color"});
    GoalSphere goal;
    goal.center_m = r.vec<3>(g["center_m"], "goal.center_m");
    goal.radius_m = r.number(g["radius_m"], "goal.radius_m");
    goal.color = read_color(r, g["color"], "goal.color", goal.color);
    w.goal = goal;
  }
  auto seq = [&](const char* key) {
    const YAML::Node n = root[key];
    if (n && !n.IsSequence()) r.fail(key, "expected a list");
    return n;
  };
  if (const YAML::Node cyl = seq("cylinders")) {
    for (std::size_t i = 0; i < cyl.size(); ++i) {
      const std::string f = "cylinders[" + std::to_string(i) + "]";
      const YAML::Node n = cyl[i];
      r.only_keys(n, f, {"center_xy_m", "radius_m", "z_min_m", "z_max_m", "color"});
      Cylinder c;
      c.center_xy_m = r.vec<2>(n["center_xy_m"], f + ".center_xy_m");
      c.radius_m = r.number(n["radius_m"], f + ".radius_m");
      c.z_min_m = r.number_or(n, "z_min_m", f + ".", w.arena.min_m.z());
      c.z_max_m = r.number_or(n, "z_max_m", f + ".", w.arena.max_m.z());
      c.color = read_color(r, n["color"], f + ".color", c.color);
      w.cylinders.push_back(c);
    }
  }
  if (const YAML::Node cub = seq("cuboids")) {
    for (std::size_t i = 0; i < cub.size(); ++i) {
      const std::string f = "cuboids[" + std::to_string(i) + "]";
      const YAML::Node n = cub[i];
      r.only_keys(n, f, {"center_m", "half_extent_m", "color"});
      Cuboid b;
      b.center_m = r.vec<3>(n["center_m"], f + ".center_m");
      b.half_extent_m = r.vec<3>(n["half_extent_m"], f + ".half_extent_m");
      b.color = read_color(r, n["color"], f + ".color", b.color);
      w.cuboids.push_back(b);
    }
  }
  if (const YAML::Node fans = seq("fans")) {
    for (std::size_t i = 0; i < fans.size(); ++i) {
      const std::string f = "fans[" + std::to_string(i) + "]";
      const YAML::Node n = fans[i];
      r.only_keys(n, f,
                  {"position_m", "direction", "speed_mps", "nozzle_radius_m", "spread_rad",
                   "range_m", "gust_std_fraction", "gust_time_constant_s"});
      Fan fan;
      fan.p_W_m = r.vec<3>(n["position_m"], f + ".position_m");
      fan.direction_W = r.vec<3>(n["direction"], f + ".direction");
      fan.speed_mps = r.number(n["speed_mps"], f + ".speed_mps");
      fan.nozzle_radius_m = r.number_or(n, "nozzle_radius_m", f + ".", fan.nozzle_radius_m);
      fan.spread_rad = r.number_or(n, "spread_rad", f + ".", fan.spread_rad);
      fan.range_m = r.number_or(n, "range_m", f + ".", fan.range_m);
      fan.gust_std_fraction = r.number_or(n, "gust_std_fraction", f + ".", fan.gust_std_fraction);
      fan.gust_time_constant_s =
          r.number_or(n, "gust_time_constant_s", f + ".", fan.gust_time_constant_s);
      w.fans.push_back(fan);
    }
  }
  try {
    w.validate();
  } catch (const FileFormatError&) {
    throw;
  } catch (const SimError& e) {
    throw FileFormatError(source + ": " + e.what());
  }
  return w;
}

void save_world(const World& world, const std::filesystem::path& path) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw SimError("save_world: cannot open '" + path.string() + "' for writing");
  out << world_to_yaml(world);
  if (!out) throw SimError("save_world: failed writing '" + path.string() + "'");
}

World load_world(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileFormatError(path.string() + ": cannot open world file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return world_from_yaml(ss.str(), path.string());
}

}  // namespace dvpf::sim
