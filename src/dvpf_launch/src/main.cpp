// dvpf_launch FILE.yaml: starts the nodes of a launch file and supervises them (launcher.hpp).
#include <signal.h>
#include <unistd.h>

#include <exception>
#include <filesystem>
#include <iostream>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <system_error>
#include <vector>

#include "dvpf/io/args.hpp"
#include "dvpf/io/log.hpp"
#include "dvpf/io/stop_signal.hpp"
#include "dvpf/launch/deployment.hpp"
#include "dvpf/launch/launch_file.hpp"
#include "dvpf/launch/launcher.hpp"

namespace fs = std::filesystem;
namespace io = dvpf::io;
namespace dl = dvpf::launch;

namespace {

constexpr const char* kUsage =
    "dvpf_launch FILE.yaml [--deployment DEPLOY.yaml --host NAME]\n"
    "       dvpf_launch --deployment DEPLOY.yaml --host NAME --dds-config-dir DIR --print-dds-env";

// Removes a folder this process made when it goes out of scope.
struct OwnedDir {
  fs::path path;
  ~OwnedDir() {
    std::error_code ec;
    if (!path.empty()) fs::remove_all(path, ec);
  }
};

int start(const dl::LaunchFile& launch, const std::vector<std::string>& prefixes, bool check,
          double stop_timeout_s);

int run(int argc, char** argv) {
  std::vector<std::string> all(argv + 1, argv + argc);
  // The one positional argument: the first one that is neither an option nor its value.
  const std::set<std::string> with_value = {"--stop-timeout", "--prefix",  "--log-level",
                                            "--deployment",   "--host",    "--dds-config-dir",
                                            "--security",     "--identity"};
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
  std::string deployment_file, host, dds_config_dir, security_dir, identity;
  bool print_dds_env = false;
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
  parser.option("--deployment", "FILE",
                "deployment file (deployment.hpp): the nodes get DDS configuration generated "
                "for --host (unicast peers, its address, both vendors)",
                &deployment_file);
  parser.option("--host", "NAME", "this host's name in the deployment file", &host);
  parser.option("--dds-config-dir", "DIR",
                "where the generated DDS configuration is written (default: a temporary "
                "folder removed on exit)",
                &dds_config_dir);
  parser.flag("--print-dds-env",
              "write the DDS configuration for --host into --dds-config-dir, print the "
              "environment (export lines) that makes tools on this host use it, and exit",
              &print_dds_env);
  parser.option("--security", "DIR",
                "DDS Security (a dvpf_keystore folder; needs --deployment): each node runs with "
                "the identity named like the node; a node whose files are missing is an error "
                "and nothing starts",
                &security_dir);
  parser.option("--identity", "NAME",
                "with --print-dds-env and --security: the identity of the tool", &identity);
  io::add_log_level_option(parser);
  if (!parser.parse(options)) {
    std::cout << parser.help();
    return 0;
  }
  if (!security_dir.empty() && deployment_file.empty()) {
    throw io::UsageError("--security needs --deployment and --host");
  }
  if (deployment_file.empty() != host.empty()) {
    throw io::UsageError("--deployment and --host go together");
  }
  std::map<std::string, std::string> dds_env;
  OwnedDir owned;
  if (!deployment_file.empty()) {
    const dl::Deployment deployment = dl::load_deployment(deployment_file);
    deployment.host(host);  // names the known hosts when it is not one of them
    if (dds_config_dir.empty()) {
      if (print_dds_env) throw io::UsageError("--print-dds-env needs --dds-config-dir");
      owned.path =
          fs::temp_directory_path() / ("dvpf_dds_" + host + "_" + std::to_string(::getpid()));
      dds_config_dir = owned.path.string();
    }
    if (print_dds_env) {
      std::optional<dl::SecurityIdentity> sec;
      if (!security_dir.empty()) {
        if (identity.empty()) throw io::UsageError("--print-dds-env --security needs --identity");
        sec = dl::SecurityIdentity{fs::absolute(security_dir), identity};
      }
      dds_env = dl::write_dds_config(deployment, host, dds_config_dir, sec ? &*sec : nullptr);
      for (const auto& [k, v] : dds_env) std::cout << "export " << k << "='" << v << "'\n";
      return 0;
    }
    if (file.empty()) throw io::UsageError("missing the launch file (FILE.yaml)");
    dl::LaunchFile launch = dl::load_launch_file(file);
    for (const auto& [k, v] : dl::deployment_environment(deployment)) launch.env[k] = v;
    if (security_dir.empty()) {
      for (const auto& [k, v] : dl::write_dds_config(deployment, host, dds_config_dir)) {
        launch.env[k] = v;
      }
    } else {
      // One identity per node, named like the node; every one checked before anything starts.
      for (dl::NodeSpec& n : launch.nodes) {
        const dl::SecurityIdentity sec{fs::absolute(security_dir), n.name};
        for (const auto& [k, v] :
             dl::write_dds_config(deployment, host, fs::path(dds_config_dir) / n.name, &sec)) {
          n.env[k] = v;
        }
      }
    }
    return start(launch, prefixes, check, stop_timeout_s);
  } else if (print_dds_env) {
    throw io::UsageError("--print-dds-env needs --deployment and --host");
  }
  if (file.empty()) throw io::UsageError("missing the launch file (FILE.yaml)");
  return start(dl::load_launch_file(file), prefixes, check, stop_timeout_s);
}

int start(const dl::LaunchFile& launch, const std::vector<std::string>& prefixes, bool check,
          double stop_timeout_s) {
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
