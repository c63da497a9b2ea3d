// The subcommands of dvpf_learn. Each lives in its own source file, src/<name>_command.cpp,
// and is listed in main.cpp. To add one (e.g. `reward`): write reward_command.cpp defining
// reward_subcommand(), declare it here, add it to kCommands in main.cpp and to the
// dvpf_learn sources in CMakeLists.txt.
#pragma once

#include "dvpf/io/args.hpp"

namespace dvpf::learner {

/// `dvpf_learn transition`: learn transition kernels, print and save Table 1.
io::Subcommand transition_subcommand();

}  // namespace dvpf::learner
