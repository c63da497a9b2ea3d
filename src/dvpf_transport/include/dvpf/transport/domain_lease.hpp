// The one place that hands out DDS domain ids to tests (and to scripts such as the soak run),
// so that any number of test suites, checkouts and build trees can run at the same time on
// one host without seeing each other's traffic.
//
//   dvpf::transport::DomainLease lease;          // in a test fixture (or at the top of a test)
//   options.domain_id = lease.id();              // this process's participants
//   {exe, "--domain-id", lease.id_string()}      // node processes started by the test
//
// A lease is an exclusive lock (flock) on a file `<dir>/domain-<id>.lock` (dir: env
// DVPF_DOMAIN_LEASE_DIR, default /tmp/dvpf-dds-domains). The kernel drops the lock when the
// last descriptor of it closes, so a crashed test never leaks an id; the descriptor is
// inherited by child processes (no close-on-exec), so an id stays taken while a node that a
// test started is still alive, even if the test itself died. Ids are handed out round-robin
// over the pool (a host-wide cursor), so an id just released is the last to be reused.
// An id is also skipped while any process on the host (a checkout without leases, a demo)
// has a UDP socket on that domain's discovery ports (7400 + 250 id + {0, 1, 10, 11}, the
// RTPS default port mapping both vendors use): read from /proc/net/udp and /proc/net/udp6.
//
// Pool: ids 1..232 (0 is the default domain of real runs); env DVPF_TEST_DOMAINS="LO-HI"
// narrows it. Scanning starts at 174 on a fresh host, above the fixed ids tests used before.
#pragma once

#include <chrono>
#include <string>

namespace dvpf::transport {

class DomainLease {
 public:
  /// Takes a free domain id; waits (polling) up to `timeout` for one to become free, then
  /// throws std::runtime_error naming the pool, the lock directory and what held the ids.
  explicit DomainLease(std::chrono::milliseconds timeout = std::chrono::seconds(120));
  ~DomainLease();
  DomainLease(DomainLease&& other) noexcept;
  DomainLease& operator=(DomainLease&& other) noexcept;
  DomainLease(const DomainLease&) = delete;
  DomainLease& operator=(const DomainLease&) = delete;

  /// The leased DDS domain id.
  int id() const { return id_; }
  std::string id_string() const { return std::to_string(id_); }
  /// Gives the id back now (also done by the destructor).
  void release();

  /// The pool [lo, hi] from DVPF_TEST_DOMAINS (default 1..232). Throws std::invalid_argument
  /// for a malformed value.
  static std::pair<int, int> pool();
  /// True when a UDP socket on this host is bound to one of domain `id`'s discovery ports.
  static bool domain_in_use_on_host(int id);

 private:
  int id_ = -1;
  int fd_ = -1;
};

}  // namespace dvpf::transport
