#include "dvpf/io/config.hpp"

#include <cmath>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

#include "dvpf/io/atomic_file.hpp"
#include "dvpf/io/io_error.hpp"
#include "dvpf/io/yaml_reader.hpp"

namespace dvpf::io {
namespace {

// The DvpfConfig layout on the one YAML base (io::YamlReader): errors are IoErrors with the
// line and column of the offending node, "<file>:<line>:<col> (<key>): <problem>".
[[noreturn]] void raise_io_error(const YamlIssue& issue) {
  throw IoError({issue.source, issue.line, issue.column, issue.path}, issue.problem);
}

class Parser {
 public:
  explicit Parser(std::string source) : reader_(std::move(source), &raise_io_error) {}

  [[noreturn]] void fail(const YAML::Node& node, const std::string& key,
                         const std::string& message) const {
    reader_.fail_at(node, key, message);
  }

  // Checks that `node` is a map whose keys are all in `allowed`.
  void expect_map(const YAML::Node& node, const std::string& path,
                  const std::set<std::string>& allowed) const {
    if (!node.IsMap()) fail(node, path, "expected a mapping");
    for (const auto& kv : node) {
      const std::string key = kv.first.as<std::string>();
      if (!allowed.contains(key)) {
        std::string list;
        for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
        fail(kv.first, YamlReader::join(path, key),
             "unknown key '" + key + "' (expected one of: " + list + ")");
      }
    }
  }

  template <class T>
  void read(const YAML::Node& map, const std::string& path, const char* key, T& out) const {
    const YAML::Node node = map[key];
    if (!node) return;
    const std::string full = YamlReader::join(path, key);
    if (!node.IsScalar()) fail(node, full, "expected a scalar value");
    if constexpr (std::is_unsigned_v<T>) {
      if (!node.Scalar().empty() && node.Scalar().front() == '-') {
        fail(node, full, "expected a nonnegative integer, got '" + node.Scalar() + "'");
      }
    }
    out = reader_.value<T>(node, full, type_name<T>());
    if constexpr (std::is_floating_point_v<T>) {
      if (!std::isfinite(out))
        fail(node, full, "value must be finite, got '" + node.Scalar() + "'");
    }
  }

  template <class T>
  static const char* type_name() {
    if constexpr (std::is_same_v<T, bool>) return "true or false";
    if constexpr (std::is_floating_point_v<T>) return "a number";
    if constexpr (std::is_integral_v<T>) return "an integer";
    return "a string";
  }

  void axis(const YAML::Node& lattice, const char* name, core::AxisSpec& out) const {
    const YAML::Node node = lattice[name];
    if (!node) return;
    const std::string path = std::string("lattice.") + name;
    expect_map(node, path, {"min_m", "max_m", "bins"});
    read(node, path, "min_m", out.min_m);
    read(node, path, "max_m", out.max_m);
    read(node, path, "bins", out.bins);
  }

  DvpfConfig parse(const YAML::Node& root, DvpfConfig c) const {
    if (root.IsNull()) return c;  // empty file: all defaults
    expect_map(root, "", {"lattice", "dt_s", "observation", "demonstrations", "training"});
    if (const YAML::Node lat = root["lattice"]) {
      expect_map(lat, "lattice", {"x", "y", "z", "yaw_bins"});
      axis(lat, "x", c.lattice.x);
      axis(lat, "y", c.lattice.y);
      axis(lat, "z", c.lattice.z);
      read(lat, "lattice", "yaw_bins", c.lattice.yaw_bins);
      try {
        core::Lattice check(c.lattice);
      } catch (const std::invalid_argument& e) {
        fail(lat, "lattice", std::string("invalid lattice: ") + e.what());
      }
    }
    if (root["dt_s"]) {
      read(root, "", "dt_s", c.dt_s);
      if (!(c.dt_s > 0.0)) fail(root["dt_s"], "dt_s", "must be > 0");
    }
    if (const YAML::Node obs = root["observation"]) {
      expect_map(obs, "observation", {"sigma_fraction"});
      read(obs, "observation", "sigma_fraction", c.observation_sigma_fraction);
      if (!(c.observation_sigma_fraction > 0.0)) {
        fail(obs["sigma_fraction"], "observation.sigma_fraction", "must be > 0");
      }
    }
    if (const YAML::Node demos = root["demonstrations"]) {
      expect_map(demos, "demonstrations", {"command_sampling"});
      std::string s;
      read(demos, "demonstrations", "command_sampling", s);
      if (demos["command_sampling"]) {
        if (s == "zero_order_hold") {
          c.command_sampling = CommandSampling::kZeroOrderHold;
        } else if (s == "step_average") {
          c.command_sampling = CommandSampling::kStepAverage;
        } else {
          fail(demos["command_sampling"], "demonstrations.command_sampling",
               "expected zero_order_hold or step_average, got '" + s + "'");
        }
      }
    }
    if (const YAML::Node tr = root["training"]) {
      const std::string p = "training";
      expect_map(tr, p,
                 {"optimizer", "epochs", "batch_size", "learning_rate", "lr_decay", "seed",
                  "init_stddev", "moment_weight", "likelihood_weight", "speed_scaled",
                  "min_speed_mps", "min_yaw_rate_radps"});
      core::TransitionTrainOptions& o = c.training;
      if (tr["optimizer"]) {
        std::string s;
        read(tr, p, "optimizer", s);
        if (s == "adam") {
          o.optimizer = core::TransitionTrainOptions::Optimizer::kAdam;
        } else if (s == "sgd") {
          o.optimizer = core::TransitionTrainOptions::Optimizer::kSgd;
        } else {
          fail(tr["optimizer"], p + ".optimizer", "expected adam or sgd, got '" + s + "'");
        }
      }
      read(tr, p, "epochs", o.epochs);
      read(tr, p, "batch_size", o.batch_size);
      read(tr, p, "learning_rate", o.learning_rate);
      read(tr, p, "lr_decay", o.lr_decay);
      read(tr, p, "seed", o.seed);
      read(tr, p, "init_stddev", o.init_stddev);
      read(tr, p, "moment_weight", o.moment_weight);
      read(tr, p, "likelihood_weight", o.likelihood_weight);
      read(tr, p, "speed_scaled", o.speed_scaled);
      if (!(o.moment_weight >= 0.0))
        fail(tr["moment_weight"], p + ".moment_weight", "must be >= 0");
      if (!(o.likelihood_weight >= 0.0) || !std::isfinite(o.likelihood_weight)) {
        fail(tr["likelihood_weight"], p + ".likelihood_weight", "must be finite and >= 0");
      }
      read(tr, p, "min_speed_mps", c.min_speed_mps);
      read(tr, p, "min_yaw_rate_radps", c.min_yaw_rate_radps);
      if (!(c.min_speed_mps >= 0.0))
        fail(tr["min_speed_mps"], p + ".min_speed_mps", "must be >= 0");
      if (!(c.min_yaw_rate_radps >= 0.0)) {
        fail(tr["min_yaw_rate_radps"], p + ".min_yaw_rate_radps", "must be >= 0");
      }
      if (o.epochs < 0) fail(tr["epochs"], p + ".epochs", "must be >= 0");
      if (o.batch_size < 1) fail(tr["batch_size"], p + ".batch_size", "must be >= 1");
      if (!(o.learning_rate > 0.0)) fail(tr["learning_rate"], p + ".learning_rate", "must be > 0");
      if (!(o.lr_decay > 0.0 && o.lr_decay <= 1.0)) {
        fail(tr["lr_decay"], p + ".lr_decay", "must be in (0, 1]");
      }
      if (!(o.init_stddev >= 0.0)) fail(tr["init_stddev"], p + ".init_stddev", "must be >= 0");
    }
    return c;
  }

 private:
  YamlReader reader_;
};

}  // namespace

core::LatticeSpec default_lattice_spec() {
  core::LatticeSpec spec;
  spec.x = {-2.5, 2.5, 34};
  spec.y = {-2.5, 2.5, 34};
  spec.z = {0.0, 2.0, 21};
  spec.yaw_bins = 16;
  return spec;
}

DvpfConfig parse_config(std::string_view yaml, const std::string& source, const DvpfConfig& base) {
  YAML::Node root;
  try {
    root = YAML::Load(std::string(yaml));
  } catch (const YAML::Exception& e) {
    const std::size_t line = e.mark.line >= 0 ? static_cast<std::size_t>(e.mark.line) + 1 : 0;
    const std::size_t col = e.mark.column >= 0 ? static_cast<std::size_t>(e.mark.column) + 1 : 0;
    throw IoError({source, line, col}, "YAML syntax error: " + e.msg);
  }
  try {
    return Parser(source).parse(root, base);
  } catch (const YAML::Exception& e) {
    throw IoError({source}, std::string("YAML error: ") + e.what());
  }
}

DvpfConfig load_config(const std::filesystem::path& path, const DvpfConfig& base) {
  return parse_config(read_file(path, kMaxConfigFileBytes), path.string(), base);
}

std::string to_yaml(const DvpfConfig& c) {
  std::ostringstream out;
  out.precision(std::numeric_limits<double>::max_digits10);
  const auto axis = [&](const char* name, const core::AxisSpec& a) {
    out << "  " << name << ": {min_m: " << a.min_m << ", max_m: " << a.max_m << ", bins: " << a.bins
        << "}\n";
  };
  out << "lattice:\n";
  axis("x", c.lattice.x);
  axis("y", c.lattice.y);
  axis("z", c.lattice.z);
  out << "  yaw_bins: " << c.lattice.yaw_bins << "\n";
  out << "dt_s: " << c.dt_s << "\n";
  out << "observation:\n  sigma_fraction: " << c.observation_sigma_fraction << "\n";
  out << "demonstrations:\n  command_sampling: "
      << (c.command_sampling == CommandSampling::kZeroOrderHold ? "zero_order_hold"
                                                                : "step_average")
      << "\n";
  const core::TransitionTrainOptions& o = c.training;
  out << "training:\n"
      << "  optimizer: "
      << (o.optimizer == core::TransitionTrainOptions::Optimizer::kAdam ? "adam" : "sgd") << "\n"
      << "  epochs: " << o.epochs << "\n"
      << "  batch_size: " << o.batch_size << "\n"
      << "  learning_rate: " << o.learning_rate << "\n"
      << "  lr_decay: " << o.lr_decay << "\n"
      << "  seed: " << o.seed << "\n"
      << "  init_stddev: " << o.init_stddev << "\n"
      << "  moment_weight: " << o.moment_weight << "\n"
      << "  likelihood_weight: " << o.likelihood_weight << "\n"
      << "  speed_scaled: " << (o.speed_scaled ? "true" : "false") << "\n"
      << "  min_speed_mps: " << c.min_speed_mps << "\n"
      << "  min_yaw_rate_radps: " << c.min_yaw_rate_radps << "\n";
  return out.str();
}

}  // namespace dvpf::io
