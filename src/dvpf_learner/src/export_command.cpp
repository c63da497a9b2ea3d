// `dvpf_learn export`: writes a DVPF-TRANSITION or DVPF-POLICY file as HDF5 for readers outside
// DVPF (Python + h5py); the layout is documented in dvpf/hdf5/model_export.hpp.
#include <iostream>
#include <string>

#include "dvpf/hdf5/model_export.hpp"
#include "dvpf/io/args.hpp"
#include "dvpf/io/log.hpp"
#include "subcommands.hpp"

namespace dvpf::learner {
namespace {

int run_export(std::span<const std::string> args) {
  std::string model_path, out_path;
  io::ArgParser p("dvpf_learn export",
                  "Exports a model file (DVPF-TRANSITION or DVPF-POLICY, detected by its magic)\n"
                  "as HDF5 with named datasets and units: lattice, transition kernels, and for\n"
                  "policies R, Q, V of DVPF and vanilla and the speed model. Read it with h5py;\n"
                  "the layout is in src/dvpf_hdf5/README.md.");
  p.option("--model", "MODEL", "model file to export (dvpf_learn transition or reward)",
           &model_path)
      .required();
  p.option("--out", "FILE.h5", "HDF5 file to write (atomically)", &out_path).required();
  if (!p.parse(args)) {
    std::cout << p.help();
    return 0;
  }
  const std::string kind = hdf5::export_model_file(model_path, out_path);
  io::log_info("wrote ", kind, " model ", model_path, " as HDF5 ", out_path);
  return 0;
}

}  // namespace

io::Subcommand export_subcommand() {
  return {"export", "write a model file as HDF5 (for Python / h5py)", run_export};
}

}  // namespace dvpf::learner
