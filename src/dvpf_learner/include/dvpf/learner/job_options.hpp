// One table per learner job option: its YAML key (also the learner service's request
// parameter), its dvpf_learn flag, the options field it sets, its default (the field's default
// in the options struct), its check and its documentation. The command line
// (src/<job>_command.cpp), the service's YAML parameters (src/service_params.cpp), the
// service's request parameters (src/request_params.cpp) and to_yaml all read these tables, so
// a value is refused with the same words on every path, when it is parsed:
//
//   dvpf_learn reward ... --gamma 1.5         "--gamma: must be in [0, 1)"          (exit 2)
//   learner_service.yaml  reward: {gamma: 1.5} "<file>: reward.gamma: must be in [0, 1)"
//   request parameter     gamma = 1.5          "bad request: parameter 'gamma': must be in [0, 1)"
//
// A new option: one row in the table of its job (job_options.cpp); the paths it is read on
// are the row's `paths`.
#pragma once

#include <cstdint>
#include <ostream>
#include <set>
#include <span>
#include <sstream>
#include <string>
#include <variant>

#include "dvpf/io/args.hpp"
#include "dvpf/io/config.hpp"
#include "dvpf/learner/evaluate_job.hpp"
#include "dvpf/learner/reward_job.hpp"

namespace dvpf::learner {

/// Where an option is read (a bit set).
enum OptionPath : unsigned {
  kCommandLine = 1U,  ///< a dvpf_learn flag
  kYamlParams = 2U,   ///< a key of the service's parameter file (the table's section)
  kRequest = 4U,      ///< a parameter of a service request
  kEveryPath = 7U,
};

/// The problem with a value ("must be > 0"), or "" when the value is fine.
using OptionCheck = std::string (*)(double value);

template <class Options>
struct JobOption {
  using Field =
      std::variant<double& (*)(Options&), int& (*)(Options&), std::uint64_t& (*)(Options&)>;
  const char* key;      ///< YAML key and request parameter
  const char* flag;     ///< dvpf_learn flag (nullptr: none)
  const char* metavar;  ///< of the flag
  const char* doc;      ///< --help text; " (default <value>)" is appended
  Field field;
  OptionCheck check = nullptr;  ///< nullptr: any value of the type
  unsigned paths = kEveryPath;
};

/// `dvpf_learn reward` and the service's "learn reward"; YAML section `reward`.
std::span<const JobOption<RewardJobOptions>> reward_options();
/// The vehicle limits of the reward job; YAML section `vehicle_limits`.
std::span<const JobOption<RewardJobOptions>> vehicle_limit_options();
/// `dvpf_learn evaluate` and the service's "plan"; YAML section `evaluate`.
std::span<const JobOption<EvaluateJobOptions>> evaluate_options();
/// `dvpf_learn transition` and the service's "learn transition" (over the DvpfConfig; its YAML
/// is the DvpfConfig file, io::load_config, which checks the same keys with the same words).
std::span<const JobOption<io::DvpfConfig>> transition_options();

/// The option's value in `values`.
template <class Options>
double option_value(const JobOption<Options>& o, const Options& values) {
  return std::visit(
      [&](auto field) { return static_cast<double>(field(const_cast<Options&>(values))); },
      o.field);
}

/// The problem with the option's value in `values`, "" when none.
template <class Options>
std::string option_problem(const JobOption<Options>& o, const Options& values) {
  return o.check != nullptr ? o.check(option_value(o, values)) : std::string();
}

/// The option's value as text (as the YAML and --help show it).
template <class Options>
std::string option_text(const JobOption<Options>& o, const Options& values) {
  std::ostringstream s;
  s.precision(12);
  std::visit([&](auto field) { s << field(const_cast<Options&>(values)); }, o.field);
  return s.str();
}

/// The keys of the options read on `path`.
template <class Options>
std::set<std::string> option_keys(std::span<const JobOption<Options>> table, OptionPath path) {
  std::set<std::string> keys;
  for (const JobOption<Options>& o : table) {
    if ((o.paths & path) != 0U) keys.insert(o.key);
  }
  return keys;
}

/// Adds the table's flags to `parser`, bound to `parsed` (apply_flags copies what was given).
template <class Options>
void add_flags(io::ArgParser& parser, std::span<const JobOption<Options>> table, Options* parsed) {
  static const Options defaults{};
  for (const JobOption<Options>& o : table) {
    if ((o.paths & kCommandLine) == 0U || o.flag == nullptr) continue;
    const std::string help = std::string(o.doc) + " (default " + option_text(o, defaults) + ")";
    std::visit([&](auto field) { parser.option(o.flag, o.metavar, help, &field(*parsed)); },
               o.field);
  }
}

/// For each flag of the table given on the command line: checks its value in `parsed`
/// (io::UsageError "<flag>: <problem>") and copies it into *target.
template <class Options>
void apply_flags(const io::ArgParser& parser, std::span<const JobOption<Options>> table,
                 const Options& parsed, Options* target) {
  for (const JobOption<Options>& o : table) {
    if ((o.paths & kCommandLine) == 0U || o.flag == nullptr || !parser.given(o.flag)) continue;
    if (const std::string problem = option_problem(o, parsed); !problem.empty()) {
      throw io::UsageError(std::string(o.flag) + ": " + problem);
    }
    std::visit([&](auto field) { field(*target) = field(const_cast<Options&>(parsed)); }, o.field);
  }
}

/// "key: value, key: value" of the options read from YAML (the body of a flow mapping).
template <class Options>
std::string options_yaml(std::span<const JobOption<Options>> table, const Options& values) {
  std::string out;
  for (const JobOption<Options>& o : table) {
    if ((o.paths & kYamlParams) == 0U) continue;
    out += (out.empty() ? "" : ", ") + std::string(o.key) + ": " + option_text(o, values);
  }
  return out;
}

}  // namespace dvpf::learner
