#include "dvpf/estimator/params.hpp"

#include <sstream>

#include "dvpf/core/duration.hpp"
#include "dvpf/io/config.hpp"

namespace dvpf::estimator {
namespace {

// Reads config_file (lattice, dt_s) with dvpf_io; errors become ParamsError.
io::DvpfConfig load_dvpf_config(const std::filesystem::path& path, const std::string& source) {
  if (path.empty()) return {};
  try {
    return io::load_config(path);
  } catch (const std::exception& e) {
    throw node::ParamsError(source + ": config_file: " + e.what());
  }
}

std::string lattice_yaml(const core::LatticeSpec& s) {
  std::ostringstream o;
  o << "{x: [" << s.x.min_m << ", " << s.x.max_m << ", " << s.x.bins << "], y: [" << s.y.min_m
    << ", " << s.y.max_m << ", " << s.y.bins << "], z: [" << s.z.min_m << ", " << s.z.max_m << ", "
    << s.z.bins << "], yaw_bins: " << s.yaw_bins << "}";
  return o.str();
}

}  // namespace

PerceptionParams parse_perception_params(std::string_view yaml, const std::string& source,
                                         const std::filesystem::path& base_dir) {
  PerceptionParams p;
  const node::YamlReader r(source);
  const YAML::Node root = r.load(std::string(yaml));
  std::string config;
  if (!root.IsNull()) {
    auto keys = node::YamlReader::common_keys();
    keys.insert({"config_file", "max_points", "min_points", "points_for_full"});
    r.check_keys(root, "", keys);
    r.get_common(root, &p.common);
    r.get(root, "", "config_file", &config);
    std::uint64_t max_points = p.voxelizer.max_points;
    r.get(root, "", "max_points", &max_points);
    p.voxelizer.max_points = static_cast<std::size_t>(max_points);
    r.get(root, "", "min_points", &p.voxelizer.min_points);
    r.get(root, "", "points_for_full", &p.voxelizer.points_for_full);
  }
  p.config_file = node::resolve_path(config, base_dir);
  p.lattice = load_dvpf_config(p.config_file, source).lattice;
  try {
    p.common.validate();
    p.voxelizer.validate();
  } catch (const std::exception& e) {
    throw node::ParamsError(source + ": " + e.what());
  }
  return p;
}

BeliefTrackerParams parse_belief_tracker_params(std::string_view yaml, const std::string& source,
                                                const std::filesystem::path& base_dir) {
  BeliefTrackerParams p;
  const node::YamlReader r(source);
  const YAML::Node root = r.load(std::string(yaml));
  std::string config;
  std::string model;
  if (!root.IsNull()) {
    auto keys = node::YamlReader::common_keys();
    keys.insert({"config_file", "model_file", "nominal_move_probability", "wait_for_model",
                 "publish_estimate", "tracker"});
    r.check_keys(root, "", keys);
    r.get_common(root, &p.common);
    r.get(root, "", "config_file", &config);
    r.get(root, "", "model_file", &model);
    r.get(root, "", "nominal_move_probability", &p.nominal_move_probability);
    r.get(root, "", "wait_for_model", &p.wait_for_model);
    r.get(root, "", "publish_estimate", &p.publish_estimate);
    if (const YAML::Node n = root["tracker"]) {
      r.check_keys(n, "tracker",
                   {"observation_cell_fraction", "gate_sigma", "prune_threshold",
                    "command_timeout_s", "max_gap_s"});
      r.get(n, "tracker", "observation_cell_fraction", &p.tracker.observation_cell_fraction);
      r.get(n, "tracker", "gate_sigma", &p.tracker.gate_sigma);
      r.get(n, "tracker", "prune_threshold", &p.tracker.prune_threshold);
      double timeout_s = static_cast<double>(p.tracker.command_timeout_ns) * 1e-9;
      double gap_s = static_cast<double>(p.tracker.max_gap_ns) * 1e-9;
      r.get(n, "tracker", "command_timeout_s", &timeout_s);
      r.get(n, "tracker", "max_gap_s", &gap_s);
      if (!(timeout_s > 0.0 && timeout_s < 3600.0))
        r.fail("tracker.command_timeout_s", "must be in (0, 3600)");
      if (!(gap_s > 0.0 && gap_s < 3600.0)) r.fail("tracker.max_gap_s", "must be in (0, 3600)");
      p.tracker.command_timeout_ns = core::to_nanos(timeout_s);
      p.tracker.max_gap_ns = core::to_nanos(gap_s);
    }
  }
  p.config_file = node::resolve_path(config, base_dir);
  p.model_file = node::resolve_path(model, base_dir);
  const io::DvpfConfig c = load_dvpf_config(p.config_file, source);
  p.lattice = c.lattice;
  p.dt_s = c.dt_s;
  if (!(p.nominal_move_probability >= 0.0 && p.nominal_move_probability <= 1.0)) {
    r.fail("nominal_move_probability", "must be in [0, 1]");
  }
  try {
    p.common.validate();
  } catch (const std::exception& e) {
    throw node::ParamsError(source + ": " + e.what());
  }
  return p;
}

PerceptionParams load_perception_params(const std::filesystem::path& path) {
  if (path.empty()) return parse_perception_params("", "<defaults>", ".");
  return parse_perception_params(node::read_text_file(path), path.string(), path.parent_path());
}

BeliefTrackerParams load_belief_tracker_params(const std::filesystem::path& path) {
  if (path.empty()) return parse_belief_tracker_params("", "<defaults>", ".");
  return parse_belief_tracker_params(node::read_text_file(path), path.string(), path.parent_path());
}

std::string to_yaml(const PerceptionParams& p) {
  std::ostringstream o;
  o << node::common_to_yaml(p.common) << "config_file: \"" << p.config_file.string() << "\"\n"
    << "# lattice (from config_file): " << lattice_yaml(p.lattice) << "\n"
    << "max_points: " << p.voxelizer.max_points << "\n"
    << "min_points: " << p.voxelizer.min_points << "\n"
    << "points_for_full: " << p.voxelizer.points_for_full << "\n";
  return o.str();
}

std::string to_yaml(const BeliefTrackerParams& p) {
  std::ostringstream o;
  o << node::common_to_yaml(p.common) << "config_file: \"" << p.config_file.string() << "\"\n"
    << "# lattice (from config_file): " << lattice_yaml(p.lattice) << ", dt_s " << p.dt_s << "\n"
    << "model_file: \"" << p.model_file.string() << "\"\n"
    << "nominal_move_probability: " << p.nominal_move_probability << "\n"
    << "wait_for_model: " << (p.wait_for_model ? "true" : "false") << "\n"
    << "publish_estimate: " << (p.publish_estimate ? "true" : "false") << "\n"
    << "tracker: {observation_cell_fraction: " << p.tracker.observation_cell_fraction
    << ", gate_sigma: " << p.tracker.gate_sigma
    << ", prune_threshold: " << p.tracker.prune_threshold
    << ", command_timeout_s: " << static_cast<double>(p.tracker.command_timeout_ns) * 1e-9
    << ", max_gap_s: " << static_cast<double>(p.tracker.max_gap_ns) * 1e-9 << "}\n";
  return o.str();
}

}  // namespace dvpf::estimator
