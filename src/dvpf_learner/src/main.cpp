// dvpf_learn: learning DVPF models from demonstrations. See subcommands.hpp.
#include <array>

#include "subcommands.hpp"

int main(int argc, char** argv) {
  const std::array commands = {
      dvpf::learner::transition_subcommand(),
      dvpf::learner::reward_subcommand(),
      dvpf::learner::evaluate_subcommand(),
      dvpf::learner::export_subcommand(),
  };
  return dvpf::io::run_subcommands("dvpf_learn", "Learns DVPF models from demonstrations.",
                                   commands, argc, argv);
}
