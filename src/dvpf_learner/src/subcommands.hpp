// The subcommands of dvpf_learn. Each lives in its own source file, src/<name>_command.cpp,
// and is listed in main.cpp. To add one (e.g. `reward`): write reward_command.cpp defining
// reward_subcommand(), declare it here and add it to the list in main.cpp (CMakeLists.txt
// compiles every src/*_command.cpp).
#pragma once

#include <string>
#include <vector>

#include "dvpf/core/demonstration.hpp"
#include "dvpf/io/args.hpp"
#include "dvpf/io/demonstration_csv.hpp"

namespace dvpf::learner {

/// `dvpf_learn transition`: learn transition kernels, print and save Table 1.
io::Subcommand transition_subcommand();
/// `dvpf_learn reward`: learn DVPF and vanilla rewards, save a DVPF-POLICY file
/// (reward_command.cpp).
io::Subcommand reward_subcommand();
/// `dvpf_learn evaluate`: roll both policies out, print and save Table 2 (evaluate_command.cpp).
io::Subcommand evaluate_subcommand();
/// `dvpf_learn export`: a model file as HDF5 (export_command.cpp).
io::Subcommand export_subcommand();

/// Throws io::StopRequested once SIGINT / SIGTERM arrived (reward_command.cpp).
void check_stop();
/// Loads and resamples demonstration CSVs, logging each (reward_command.cpp). Throws IoError.
std::vector<core::Demonstration> load_demos(const std::vector<std::string>& paths, double dt_s,
                                            io::CommandSampling sampling);

}  // namespace dvpf::learner
