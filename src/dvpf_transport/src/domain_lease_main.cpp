// dvpf_domain_lease: runs a command on a DDS domain id leased for it (DVPF_DOMAIN_ID in its
// environment), so that scripts (soak, latency evidence) get the same isolation as the tests.
// The lease is held for as long as the command or any process it starts runs.
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

#include "dvpf/transport/domain_lease.hpp"

namespace {

constexpr const char* kUsage =
    "usage: dvpf_domain_lease [--timeout-s N] [--] COMMAND [ARGS...]\n"
    "       dvpf_domain_lease --help\n"
    "Leases a free DDS domain id on this host (see docs/ARCHITECTURE.md, \"DDS domain ids of\n"
    "the tests\") and runs COMMAND with DVPF_DOMAIN_ID set to it; every DVPF node honours\n"
    "DVPF_DOMAIN_ID. The id stays leased until COMMAND and its children exit. The exit status\n"
    "is COMMAND's (127 when it cannot be run, 2 for usage errors, 1 when no id is free).\n"
    "Environment: DVPF_TEST_DOMAINS=LO-HI (pool, default 1-232), DVPF_DOMAIN_LEASE_DIR.\n";

}  // namespace

int main(int argc, char** argv) {
  int i = 1;
  double timeout_s = 120.0;
  for (; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    }
    if (a == "--timeout-s" && i + 1 < argc) {
      char* end = nullptr;
      timeout_s = std::strtod(argv[++i], &end);
      if (end == argv[i] || *end != '\0' || !(timeout_s >= 0.0)) {
        std::fprintf(stderr, "dvpf_domain_lease: --timeout-s: '%s' is not a number >= 0\n",
                     argv[i]);
        return 2;
      }
      continue;
    }
    if (a == "--") {
      ++i;
      break;
    }
    if (!a.empty() && a[0] == '-') {
      std::fprintf(stderr, "dvpf_domain_lease: unknown option '%s'\n%s", a.c_str(), kUsage);
      return 2;
    }
    break;
  }
  if (i >= argc) {
    std::fprintf(stderr, "dvpf_domain_lease: no command given\n%s", kUsage);
    return 2;
  }
  try {
    dvpf::transport::DomainLease lease(
        std::chrono::milliseconds(static_cast<long long>(timeout_s * 1000.0)));
    setenv("DVPF_DOMAIN_ID", lease.id_string().c_str(), 1);
    std::fprintf(stderr, "dvpf_domain_lease: domain %d\n", lease.id());
    execvp(argv[i], argv + i);  // the lease's descriptor survives exec
    std::fprintf(stderr, "dvpf_domain_lease: cannot run '%s': %s\n", argv[i], std::strerror(errno));
    return 127;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dvpf_domain_lease: %s\n", e.what());
    return 1;
  }
}
