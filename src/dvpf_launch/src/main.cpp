// dvpf_launch FILE.yaml: starts the nodes of a launch file and supervises them (launcher.hpp).
#include <signal.h>

#include <exception>
#include <filesystem>
#include <iostream>
#include <set>
#include <string>
#include <vector>

#include "dvpf/io/args.hpp"
#include "dvpf/io/log.hpp"
#include "dvpf/io/stop_signal.hpp"
#include "dvpf/launch/launch_file.hpp"
#include "dvpf/launch/launcher.hpp"

namespace fs = std::filesystem;
namespace io = dvpf::io;
namespace dl = dvpf::launch;

namespace {

constexpr const char* kUsage = "dvpf_launch FILE.yaml";

int run(int argc, char** argv) {
  std::vector<std::string> all(argv + 1, argv + argc);
  // The one positional argument: the first one that is neither an option nor its value.
  const std::set<std::string> with_value = {"--stop-timeout", "--prefix", "--log-level"};
  std::string file;
  std::vector<std::string> options;
  for (std::size_t i = 0; i < all.size(); ++i) {
    const std::string& a = all[i];
    if (with_value.contains(a) && i + 1 < all.size()) {
      options.push_back(a);
      options.push_back(all[++i]);
    } else if (!a.empty() && a[0] != '-' && file.empty()) {
      file = a;
    } else {
      options.push_back(a);
    }
  }

  double stop_timeout_s = -1.0;
  std::vector<std::string> prefixes;
  bool check = false;
  io::ArgParser parser(
      std::string(kUsage),
      "Starts the nodes of a launch file (YAML), prefixes their output with their "
      "names, stops them all on Ctrl-C / SIGTERM (SIGINT, then SIGKILL after a "
      "timeout) and fails fast when one dies. See launch_file.hpp for the format.");
  parser.option("--stop-timeout", "S",
                "seconds between SIGINT and SIGKILL on stop (default: the "
                "file's stop_timeout_s, 5)",
                &stop_timeout_s);
  parser.list("--prefix", "DIR", "extra install prefixes to search for executables", &prefixes);
  parser.flag("--check", "resolve every executable, print the command lines and exit", &check);
  io::add_log_level_option(parser);
  if (!parser.parse(options)) {
    std::cout << parser.help();
    return 0;
  }
  if (file.empty()) throw io::UsageError("missing the launch file (FILE.yaml)");

  const dl::LaunchFile launch = dl::load_launch_file(file);
  std::vector<fs::path> extra(prefixes.begin(), prefixes.end());
  const dl::SearchPath search = dl::SearchPath::from_environment(extra);
  std::vector<fs::path> executables;
  std::vector<std::string> missing;
  for (const dl::NodeSpec& n : launch.nodes) {
    try {
      executables.push_back(dl::resolve_executable(n, launch, search));
    } catch (const dl::LaunchError& e) {
      missing.push_back(e.what());
    }
  }
  if (!missing.empty()) {
    for (const std::string& m : missing) std::cerr << "[launch] error: " << m << "\n";
    std::cerr << "[launch] error: " << missing.size() << " of " << launch.nodes.size()
              << " executable(s) missing; nothing started\n";
    return 2;
  }
  if (check) {
    for (std::size_t i = 0; i < launch.nodes.size(); ++i) {
      std::cout << launch.nodes[i].name << ":";
      for (const std::string& a : dl::command_line(launch.nodes[i], executables[i])) {
        std::cout << " " << a;
      }
      std::cout << "\n";
    }
    return 0;
  }
  io::install_stop_handlers();
  // A closed stdout (e.g. `| head`) must not kill the launcher and orphan its nodes.
  ::signal(SIGPIPE, SIG_IGN);
  return dl::run(launch, executables, stop_timeout_s);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const io::UsageError& e) {
    std::cerr << "dvpf_launch: " << e.what() << "\nTry 'dvpf_launch --help'.\n";
    return 2;
  } catch (const dl::LaunchError& e) {
    std::cerr << "[launch] error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "[launch] error: " << e.what() << "\n";
    return 1;
  }
}
