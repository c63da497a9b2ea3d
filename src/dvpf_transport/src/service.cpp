#include "dvpf/transport/service.hpp"

#include <unistd.h>

#include <array>

namespace dvpf::transport {

std::string make_client_id() {
  static std::atomic<std::uint64_t> counter{0};
  std::array<char, 256> host{};
  if (gethostname(host.data(), host.size() - 1) != 0) host[0] = '\0';
  return std::string(host.data()) + "/" + std::to_string(getpid()) + "/" +
         std::to_string(++counter);
}

}  // namespace dvpf::transport
