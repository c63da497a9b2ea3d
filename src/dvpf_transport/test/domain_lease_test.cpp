// Tests of DomainLease: exclusive ids, release, inheritance by children, the host-wide
// port probe and the pool setting. Every test uses its own lease directory, so it neither
// takes nor sees the leases of test suites running at the same time.
#include "dvpf/transport/domain_lease.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <random>
#include <set>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace dvpf::transport {
namespace {

using namespace std::chrono_literals;

class DomainLeaseTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::random_device rd;
    dir_ = std::filesystem::temp_directory_path() / ("dvpf_lease_test_" + std::to_string(rd()));
    setenv("DVPF_DOMAIN_LEASE_DIR", dir_.c_str(), 1);
    unsetenv("DVPF_TEST_DOMAINS");
  }
  void TearDown() override {
    unsetenv("DVPF_DOMAIN_LEASE_DIR");
    unsetenv("DVPF_TEST_DOMAINS");
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  // True when another open file description can lock `id`'s file (nobody holds it).
  bool lockable(int id) const {
    const auto path = dir_ / ("domain-" + std::to_string(id) + ".lock");
    const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
    const bool ok = ::flock(fd, LOCK_EX | LOCK_NB) == 0;
    ::close(fd);
    return ok;
  }
  // Two adjacent ids whose discovery ports nobody on this host uses.
  static int free_pair() {
    for (int id = 200; id < 231; ++id) {
      if (!DomainLease::domain_in_use_on_host(id) && !DomainLease::domain_in_use_on_host(id + 1)) {
        return id;
      }
    }
    return -1;
  }
  std::filesystem::path dir_;
};

// Tests that leases held at the same time get distinct ids of the pool and that a released
// id can be leased again.
TEST_F(DomainLeaseTest, ConcurrentLeasesAreDistinctAndReleased) {
  std::set<int> ids;
  {
    std::vector<DomainLease> leases;
    for (int k = 0; k < 8; ++k) leases.emplace_back(5s);
    for (const auto& l : leases) {
      EXPECT_GE(l.id(), 1);
      EXPECT_LE(l.id(), 232);
      EXPECT_FALSE(lockable(l.id())) << "id " << l.id() << " is not locked while leased";
      ids.insert(l.id());
    }
    EXPECT_EQ(ids.size(), 8U);
  }
  for (int id : ids) EXPECT_TRUE(lockable(id)) << "id " << id << " still locked after release";
}

// Tests that ids go round-robin: the next lease does not take the id just released.
TEST_F(DomainLeaseTest, HandsOutIdsRoundRobin) {
  int first = 0;
  {
    DomainLease a(5s);
    first = a.id();
  }
  DomainLease b(5s);
  EXPECT_NE(b.id(), first);
}

// Tests that a child process keeps the id leased after the parent released it, until it exits.
TEST_F(DomainLeaseTest, ChildProcessesKeepTheIdUntilTheyExit) {
  DomainLease lease(5s);
  const int id = lease.id();
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    execl("/bin/sleep", "sleep", "30", static_cast<char*>(nullptr));
    _exit(127);
  }
  lease.release();
  EXPECT_EQ(lease.id(), -1);
  EXPECT_FALSE(lockable(id)) << "the child's inherited descriptor should hold the lease";
  kill(child, SIGKILL);
  waitpid(child, nullptr, 0);
  EXPECT_TRUE(lockable(id));
}

// Tests that an id whose discovery port is bound by a process without a lease is skipped.
TEST_F(DomainLeaseTest, SkipsIdsInUseOnTheHost) {
  const int id = free_pair();
  ASSERT_GT(id, 0) << "no free ids to test with";
  const int s = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  ASSERT_GE(s, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(7400 + 250 * id));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::bind(s, reinterpret_cast<sockaddr*>(&a), sizeof(a)), 0);
  EXPECT_TRUE(DomainLease::domain_in_use_on_host(id));
  const std::string range = std::to_string(id) + "-" + std::to_string(id + 1);
  setenv("DVPF_TEST_DOMAINS", range.c_str(), 1);
  for (int k = 0; k < 3; ++k) {
    DomainLease l(5s);
    EXPECT_EQ(l.id(), id + 1);
  }
  ::close(s);
  EXPECT_FALSE(DomainLease::domain_in_use_on_host(id));
}

// Tests that an exhausted pool waits, then fails with a message naming the pool.
TEST_F(DomainLeaseTest, ExhaustedPoolTimesOutWithAClearError) {
  const int id = free_pair();
  ASSERT_GT(id, 0);
  setenv("DVPF_TEST_DOMAINS", std::to_string(id).c_str(), 1);
  DomainLease held(5s);
  EXPECT_EQ(held.id(), id);
  const auto t0 = std::chrono::steady_clock::now();
  try {
    DomainLease second(300ms);
    FAIL() << "got id " << second.id() << " twice";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("no free DDS domain id in " + std::to_string(id) + ".." + std::to_string(id)),
              std::string::npos)
        << m;
    EXPECT_NE(m.find("1 leased by other processes"), std::string::npos) << m;
  }
  EXPECT_GE(std::chrono::steady_clock::now() - t0, 300ms);
}

// Tests the pool setting and its errors.
TEST_F(DomainLeaseTest, PoolFromTheEnvironment) {
  EXPECT_EQ(DomainLease::pool(), (std::pair<int, int>{1, 232}));
  setenv("DVPF_TEST_DOMAINS", "20-30", 1);
  EXPECT_EQ(DomainLease::pool(), (std::pair<int, int>{20, 30}));
  setenv("DVPF_TEST_DOMAINS", "7", 1);
  EXPECT_EQ(DomainLease::pool(), (std::pair<int, int>{7, 7}));
  for (const char* bad : {"x", "30-20", "1-300", "-3", "5-6x"}) {
    setenv("DVPF_TEST_DOMAINS", bad, 1);
    EXPECT_THROW(DomainLease::pool(), std::invalid_argument) << bad;
  }
}

}  // namespace
}  // namespace dvpf::transport
