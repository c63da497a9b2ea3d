// The one error type of dvpf_bag: a bag that cannot be written or read (a read-only or full
// folder, a corrupt or truncated file, a wrong version, an unknown or changed type). The
// message names the file (or folder) and the problem.
#pragma once

#include <stdexcept>

namespace dvpf::bag {

class BagError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace dvpf::bag
