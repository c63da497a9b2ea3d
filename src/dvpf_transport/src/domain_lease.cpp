#include "dvpf/transport/domain_lease.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace dvpf::transport {
namespace {

constexpr int kDefaultLo = 1;
constexpr int kDefaultHi = 232;
constexpr int kFirstCursor = 174;  // above the fixed ids (41..173) tests used before leases

std::filesystem::path lease_dir() {
  const char* e = std::getenv("DVPF_DOMAIN_LEASE_DIR");
  return (e != nullptr && *e != '\0') ? std::filesystem::path(e)
                                      : std::filesystem::path("/tmp/dvpf-dds-domains");
}

// Opens (creating) `path` read-write; close-on-exec only when `cloexec`.
int open_lock_file(const std::filesystem::path& path, bool cloexec) {
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | (cloexec ? O_CLOEXEC : 0), 0666);
  if (fd < 0) {
    throw std::runtime_error("domain lease: cannot open " + path.string() + ": " +
                             std::strerror(errno));
  }
  ::fchmod(fd, 0666);  // other users' test runs share the directory; best effort
  return fd;
}

// Local UDP ports bound on this host (IPv4 and IPv6), from /proc/net/udp{,6}.
bool udp_port_bound(const std::vector<int>& ports) {
  for (const char* table : {"/proc/net/udp", "/proc/net/udp6"}) {
    std::ifstream in(table);
    std::string line;
    std::getline(in, line);  // header
    while (std::getline(in, line)) {
      // "  sl  local_address rem_address ...", local_address is HEXADDR:HEXPORT
      std::istringstream s(line);
      std::string sl, local;
      if (!(s >> sl >> local)) continue;
      const std::size_t colon = local.rfind(':');
      if (colon == std::string::npos) continue;
      const long port = std::strtol(local.c_str() + colon + 1, nullptr, 16);
      for (int p : ports) {
        if (port == p) return true;
      }
    }
  }
  return false;
}

int read_cursor(int fd, int lo, int hi) {
  char buf[32] = {};
  const ssize_t n = ::pread(fd, buf, sizeof(buf) - 1, 0);
  int c = n > 0 ? std::atoi(buf) : kFirstCursor;
  if (c < lo || c > hi) c = (kFirstCursor >= lo && kFirstCursor <= hi) ? kFirstCursor : lo;
  return c;
}

void write_text(int fd, const std::string& text) {
  if (::ftruncate(fd, 0) != 0) return;
  [[maybe_unused]] const ssize_t n = ::pwrite(fd, text.data(), text.size(), 0);
}

std::string process_description() {
  std::ifstream in("/proc/self/cmdline");
  std::string cmd, arg;
  while (std::getline(in, arg, '\0')) cmd += (cmd.empty() ? "" : " ") + arg;
  return "pid " + std::to_string(::getpid()) + ": " + cmd.substr(0, 300) + "\n";
}

}  // namespace

std::pair<int, int> DomainLease::pool() {
  const char* e = std::getenv("DVPF_TEST_DOMAINS");
  if (e == nullptr || *e == '\0') return {kDefaultLo, kDefaultHi};
  int lo = -1, hi = -1;
  char tail = 0;
  const int n = std::sscanf(e, "%d-%d%c", &lo, &hi, &tail);
  if (n == 1) hi = lo;
  if ((n != 1 && n != 2) || lo < 0 || hi > kDefaultHi || lo > hi) {
    throw std::invalid_argument(std::string("DVPF_TEST_DOMAINS = '") + e +
                                "': expected LO-HI (or one id) within 0-232");
  }
  return {lo, hi};
}

bool DomainLease::domain_in_use_on_host(int id) {
  const int base = 7400 + 250 * id;
  return udp_port_bound({base, base + 1, base + 10, base + 11});
}

DomainLease::DomainLease(std::chrono::milliseconds timeout) {
  const auto [lo, hi] = pool();
  const int n = hi - lo + 1;
  const std::filesystem::path dir = lease_dir();
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  std::filesystem::permissions(dir, std::filesystem::perms::all, ec);
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    int held = 0, busy = 0;
    {
      const int pool_fd = open_lock_file(dir / "pool.lock", true);
      ::flock(pool_fd, LOCK_EX);  // serialises the cursor, not the leases
      const int cursor = read_cursor(pool_fd, lo, hi);
      for (int k = 0; k < n && id_ < 0; ++k) {
        const int id = lo + (cursor - lo + k) % n;
        const int fd = open_lock_file(dir / ("domain-" + std::to_string(id) + ".lock"), false);
        if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
          ::close(fd);
          ++held;
          continue;
        }
        if (domain_in_use_on_host(id)) {
          ::close(fd);
          ++busy;
          continue;
        }
        id_ = id;
        fd_ = fd;
        write_text(fd_, process_description());
        write_text(pool_fd, std::to_string(id == hi ? lo : id + 1) + "\n");
      }
      ::close(pool_fd);
    }
    if (id_ >= 0) return;
    if (std::chrono::steady_clock::now() >= deadline) {
      std::ostringstream m;
      m << "domain lease: no free DDS domain id in " << lo << ".." << hi << " (" << held
        << " leased by other processes, see " << dir.string() << "/domain-*.lock; " << busy
        << " in use on this host by processes without a lease); set DVPF_TEST_DOMAINS to "
           "another range";
      throw std::runtime_error(m.str());
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
}

DomainLease::~DomainLease() { release(); }

DomainLease::DomainLease(DomainLease&& other) noexcept : id_(other.id_), fd_(other.fd_) {
  other.id_ = -1;
  other.fd_ = -1;
}

DomainLease& DomainLease::operator=(DomainLease&& other) noexcept {
  if (this != &other) {
    release();
    id_ = other.id_;
    fd_ = other.fd_;
    other.id_ = -1;
    other.fd_ = -1;
  }
  return *this;
}

void DomainLease::release() {
  if (fd_ >= 0) ::close(fd_);  // children that inherited it keep the lock until they exit
  fd_ = -1;
  id_ = -1;
}

}  // namespace dvpf::transport
