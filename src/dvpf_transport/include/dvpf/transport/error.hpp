// The one exception type of the transport boundary.
#pragma once

#include <stdexcept>
#include <string>

namespace dvpf::transport {

/// Thrown when a DDS entity cannot be created or a call fails in a way the caller must see
/// (the message names the vendor, the call, the topic and the return code).
class TransportError : public std::runtime_error {
 public:
  explicit TransportError(const std::string& what) : std::runtime_error(what) {}
};

}  // namespace dvpf::transport
