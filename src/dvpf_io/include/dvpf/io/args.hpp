// Command-line parsing for DVPF executables: options bound to variables, generated --help,
// and subcommands.
//
//   std::vector<std::string> demos; std::string out; int epochs = 30;
//   ArgParser p("dvpf_learn transition", "Learns transition kernels from demonstrations.");
//   p.list("--demos", "FILE", "demonstration CSV files", &demos).required();
//   p.option("--out", "MODEL", "model file to write", &out).required();
//   p.option("--epochs", "N", "training epochs", &epochs);
//   if (!p.parse(args)) { std::cout << p.help(); return 0; }   // --help was given
//
// Syntax: `--name value`, `--name=value`; list options take every following argument up to
// the next one starting with "--" (at least one). Flags take no value. Parse errors (unknown
// option, missing value, bad number, missing required option, stray positional argument)
// throw UsageError with the option named.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace dvpf::io {

/// A command-line mistake; main prints it with a hint to --help and exits with status 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class ArgParser {
 public:
  ArgParser(std::string usage_name, std::string description);

  ArgParser& option(const std::string& name, const std::string& metavar, const std::string& help,
                    std::string* out);
  ArgParser& option(const std::string& name, const std::string& metavar, const std::string& help,
                    int* out);
  ArgParser& option(const std::string& name, const std::string& metavar, const std::string& help,
                    double* out);
  ArgParser& option(const std::string& name, const std::string& metavar, const std::string& help,
                    std::uint64_t* out);
  ArgParser& list(const std::string& name, const std::string& metavar, const std::string& help,
                  std::vector<std::string>* out);
  ArgParser& flag(const std::string& name, const std::string& help, bool* out);
  /// An option whose value goes to `apply` (which may throw UsageError to reject it).
  ArgParser& custom(const std::string& name, const std::string& metavar, const std::string& help,
                    std::function<void(const std::string&)> apply);
  /// Marks the option added last as required.
  ArgParser& required();

  /// Parses the arguments after the program (and subcommand) name. Returns false when --help
  /// (or -h) was given; nothing is validated then. Throws UsageError.
  bool parse(std::span<const std::string> args);
  /// True when the option appeared on the command line (after parse).
  bool given(std::string_view name) const;
  std::string help() const;

 private:
  struct Opt {
    std::string name;
    std::string metavar;
    std::string help;
    enum class Kind { kValue, kList, kFlag } kind;
    std::function<void(const std::string&)> set;
    bool required = false;
    bool given = false;
  };
  Opt& find(std::string_view name);

  std::string usage_name_;
  std::string description_;
  std::vector<Opt> opts_;
};

/// Adds `--log-level LEVEL` (debug|info|warn|error) that calls set_log_level when parsed.
void add_log_level_option(ArgParser& parser);

/// One subcommand of a multi-command executable.
struct Subcommand {
  std::string name;
  std::string summary;  ///< one line for the program's --help
  /// Runs with the arguments after the subcommand name; returns the exit status.
  std::function<int(std::span<const std::string> args)> run;
};

/// The main() of a multi-command executable: `program <subcommand> [options]`.
/// Handles `--help`/`-h`/`help` and an empty command line (usage, status 0 or 2), unknown
/// subcommands (2), installs the SIGINT/SIGTERM stop handlers, and maps exceptions to exit
/// statuses: UsageError -> 2 (message and hint on stderr), StopRequested -> 128 + signal,
/// any other std::exception -> 1 (logged at error level).
int run_subcommands(const std::string& program, const std::string& description,
                    std::span<const Subcommand> commands, int argc, const char* const* argv);

}  // namespace dvpf::io
