// The one exception type thrown by dvpf_sim for caller mistakes and malformed inputs.
#pragma once

#include <stdexcept>
#include <string>

namespace dvpf::sim {

/// Thrown when a caller passes an invalid argument (NaN command, non-positive step, bad
/// parameter) or when an input file is malformed. The message names the input and the
/// offending value, e.g. "set_velocity_command: vx_W_mps is NaN".
class SimError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Thrown by world and parameter file loaders. The message starts with "<file>: field '<path>'".
class FileFormatError : public SimError {
 public:
  using SimError::SimError;
};

}  // namespace dvpf::sim
