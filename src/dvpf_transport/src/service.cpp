#include "dvpf/transport/service.hpp"

#include "dvpf/transport/host.hpp"

#include <unistd.h>

#include <array>
#include <cstdlib>

namespace dvpf::transport {

std::string host_name() {
  std::array<char, 256> host{};
  if (gethostname(host.data(), host.size() - 1) != 0) return {};
  return host.data();
}

std::string default_operator_name() {
  const char* user = std::getenv("USER");
  return std::string(user != nullptr ? user : "operator") + "@" + host_name();
}

std::string make_client_id() {
  static std::atomic<std::uint64_t> counter{0};
  return host_name() + "/" + std::to_string(getpid()) + "/" + std::to_string(++counter);
}

}  // namespace dvpf::transport
