// The learner service's YAML parameters (config/learner_service.yaml): parse, load, to_yaml.
// The job options of the sections reward, vehicle_limits and evaluate are the tables of
// dvpf/learner/job_options.hpp.
#include <sstream>
#include <stdexcept>
#include <string>
#include <variant>

#include "dvpf/io/config.hpp"
#include "dvpf/learner/job_options.hpp"
#include "dvpf/learner/learner_service.hpp"

namespace dvpf::learner {
namespace {

using node::YamlReader;

// Reads the table's YAML options of section `path` (the mapping `n`) into *out, then checks
// each: "<source>: <path>.<key>: <problem>".
template <class Options>
void read_yaml_options(const YamlReader& r, const YAML::Node& n, const std::string& path,
                       std::span<const JobOption<Options>> table, Options* out) {
  for (const JobOption<Options>& o : table) {
    if ((o.paths & kYamlParams) == 0U) continue;
    std::visit([&](auto field) { r.get(n, path, o.key, &field(*out)); }, o.field);
  }
  for (const JobOption<Options>& o : table) {
    if ((o.paths & kYamlParams) == 0U) continue;
    if (const std::string problem = option_problem(o, *out); !problem.empty()) {
      r.fail(YamlReader::join(path, o.key), problem);
    }
  }
}

}  // namespace

LearnerServiceParams parse_learner_service_params(std::string_view yaml, const std::string& source,
                                                  const std::filesystem::path& base_dir) {
  LearnerServiceParams p;
  const YamlReader r(source);
  const YAML::Node root = r.load(std::string(yaml));
  if (!root.IsNull()) {
    auto keys = YamlReader::common_keys();
    keys.insert({"config", "output_dir", "publish_field", "persist_dir", "reward", "evaluate",
                 "vehicle_limits"});
    r.check_keys(root, "", keys);
    r.get_common(root, &p.common);
    std::string config, out = p.output_dir.string(),
                        field = std::string(policy_kind_name(p.publish_field));
    r.get(root, "", "config", &config);
    r.get(root, "", "output_dir", &out);
    r.get(root, "", "publish_field", &field);
    std::string persist;
    r.get(root, "", "persist_dir", &persist);
    p.persist_dir =
        persist.empty() ? std::filesystem::path() : node::resolve_path(persist, base_dir);
    p.config_file = node::resolve_path(config, base_dir);
    p.output_dir = out;
    if (field != "dvpf" && field != "vanilla") {
      r.fail("publish_field", "expected dvpf or vanilla, got '" + field + "'");
    }
    p.publish_field = field == "dvpf" ? core::PolicyKind::kDvpf : core::PolicyKind::kVanilla;
    if (const YAML::Node n = root["reward"]) {
      r.check_keys(n, "reward", option_keys(reward_options(), kYamlParams));
      read_yaml_options(r, n, "reward", reward_options(), &p.reward);
    }
    if (const YAML::Node n = root["vehicle_limits"]) {
      auto limit_keys = option_keys(vehicle_limit_options(), kYamlParams);
      limit_keys.insert("from_vehicle");
      r.check_keys(n, "vehicle_limits", limit_keys);
      read_yaml_options(r, n, "vehicle_limits", vehicle_limit_options(), &p.reward);
      r.get(n, "vehicle_limits", "from_vehicle", &p.limits_from_vehicle);
      try {
        p.reward.vehicle_limits.validate();
      } catch (const std::invalid_argument& e) {
        r.fail("vehicle_limits", e.what());
      }
    }
    if (const YAML::Node n = root["evaluate"]) {
      r.check_keys(n, "evaluate", option_keys(evaluate_options(), kYamlParams));
      read_yaml_options(r, n, "evaluate", evaluate_options(), &p.evaluate);
    }
  }
  p.common.validate();
  if (!p.config_file.empty()) p.config = io::load_config(p.config_file);
  return p;
}

LearnerServiceParams load_learner_service_params(const std::filesystem::path& path) {
  if (path.empty()) return parse_learner_service_params("", "<defaults>", ".");
  return parse_learner_service_params(node::read_text_file(path), path.string(),
                                      path.parent_path());
}

std::string to_yaml(const LearnerServiceParams& p) {
  std::ostringstream s;
  s << node::common_to_yaml(p.common) << "config: \"" << p.config_file.string() << "\"\n"
    << "output_dir: \"" << p.output_dir.string() << "\"\n"
    << "publish_field: " << policy_kind_name(p.publish_field) << "\n"
    << "persist_dir: \"" << p.persist_dir.string() << "\"\n"
    << "reward: {" << options_yaml(reward_options(), p.reward) << "}\n"
    << "evaluate: {" << options_yaml(evaluate_options(), p.evaluate) << "}\n"
    << "vehicle_limits: {" << options_yaml(vehicle_limit_options(), p.reward)
    << ", from_vehicle: " << (p.limits_from_vehicle ? "true" : "false") << "}\n";
  return s.str();
}

}  // namespace dvpf::learner
