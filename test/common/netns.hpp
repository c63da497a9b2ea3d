// Two hosts on one machine for integration tests: two network namespaces joined by a veth
// pair (iproute2), addresses from the benchmarking range 198.18.0.0/15, multicast switched
// off on the link (so only unicast discovery can work). Names carry the test process's pid,
// so concurrent checkouts never share them; everything is deleted in the destructor, also
// when the test fails. Needs root (CAP_NET_ADMIN); `available()` says why not otherwise.
#pragma once

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace dvpf::testing {

class NetnsPair {
 public:
  struct Host {
    std::string netns;
    std::string dev;
    std::string address;
  };

  /// `tag` keeps the names of two pairs of one process apart (a few letters).
  explicit NetnsPair(const std::string& tag) {
    const std::string id = tag + std::to_string(::getpid() % 100000);
    a_ = {"dvpf-" + id + "-a", "va" + id, "198.18.0.1"};
    b_ = {"dvpf-" + id + "-b", "vb" + id, "198.18.0.2"};
    if (::geteuid() != 0) {
      why_ = "not root: network namespaces need CAP_NET_ADMIN";
      return;
    }
    if (!run({"ip", "netns", "add", a_.netns}) || !run({"ip", "netns", "add", b_.netns})) {
      why_ = "'ip netns add' failed (no iproute2, or namespaces not permitted here)";
      return;
    }
    created_ = true;
    ok_ = run({"ip", "link", "add", a_.dev, "type", "veth", "peer", "name", b_.dev}) &&
          run({"ip", "link", "set", a_.dev, "netns", a_.netns}) &&
          run({"ip", "link", "set", b_.dev, "netns", b_.netns});
    for (const Host* h : {&a_, &b_}) {
      ok_ = ok_ && run({"ip", "-n", h->netns, "addr", "add", h->address + "/24", "dev", h->dev}) &&
            run({"ip", "-n", h->netns, "link", "set", h->dev, "multicast", "off"}) &&
            run({"ip", "-n", h->netns, "link", "set", h->dev, "up"}) &&
            run({"ip", "-n", h->netns, "link", "set", "lo", "up"});
    }
    if (!ok_) why_ = "setting up the veth pair failed";
  }
  ~NetnsPair() {
    if (!created_) return;
    run({"ip", "netns", "del", a_.netns});  // deletes the veth pair with it
    run({"ip", "netns", "del", b_.netns});
  }
  NetnsPair(const NetnsPair&) = delete;
  NetnsPair& operator=(const NetnsPair&) = delete;

  bool available() const { return ok_; }
  const std::string& why_not() const { return why_; }
  const Host& a() const { return a_; }
  const Host& b() const { return b_; }

  /// Cuts (or restores) the link, on host a's end: both directions stop.
  bool set_link(bool up) const {
    return run({"ip", "-n", a_.netns, "link", "set", a_.dev, up ? "up" : "down"});
  }

  /// Cuts (or restores) the link on host b's end only: host a's interface stays up, without
  /// carrier (what a drone sees when the ground station is switched off or out of range; its
  /// own radio interface keeps its address, so nodes can still start on it).
  bool set_peer_link(bool up) const {
    return run({"ip", "-n", b_.netns, "link", "set", b_.dev, up ? "up" : "down"});
  }

  /// `argv` prefixed to run inside host `h`'s namespace.
  static std::vector<std::string> in(const Host& h, std::vector<std::string> argv) {
    std::vector<std::string> out{"/usr/bin/env", "ip", "netns", "exec", h.netns};
    out.insert(out.end(), argv.begin(), argv.end());
    return out;
  }

  /// IPv4 multicast packets sent so far in the network namespace of process `pid` (IpExt
  /// OutMcastPkts of /proc/PID/net/netstat); -1 when unreadable.
  static long out_multicast_packets(pid_t pid) {
    std::ifstream in("/proc/" + std::to_string(pid) + "/net/netstat");
    std::string names, values;
    while (std::getline(in, names) && std::getline(in, values)) {
      if (names.rfind("IpExt:", 0) != 0) continue;
      std::istringstream n(names), v(values);
      std::string name, value;
      while (n >> name && v >> value) {
        if (name == "OutMcastPkts") return std::stol(value);
      }
    }
    return -1;
  }

  /// Power loss of host `h`: SIGKILL to every process in its namespace (`ip netns pids`), no
  /// cleanup anywhere. Returns how many were killed (their parents reap them).
  static int kill_all(const Host& h) {
    int killed = 0;
    const std::string cmd = "ip netns pids " + h.netns;
    FILE* p = ::popen(cmd.c_str(), "r");
    if (p == nullptr) return 0;
    char line[64];
    while (std::fgets(line, sizeof line, p) != nullptr) {
      const long pid = std::strtol(line, nullptr, 10);
      if (pid > 1 && ::kill(static_cast<pid_t>(pid), SIGKILL) == 0) ++killed;
    }
    ::pclose(p);
    return killed;
  }

  /// Runs a command to completion, output discarded; true when it exited 0.
  static bool run(const std::vector<std::string>& argv) {
    std::fflush(nullptr);  // the child must not write the parent's buffered output again
    const pid_t pid = ::fork();
    if (pid == 0) {
      std::vector<char*> a;
      for (const std::string& s : argv) a.push_back(const_cast<char*>(s.c_str()));
      a.push_back(nullptr);
      const int null_fd = ::open("/dev/null", O_WRONLY);
      ::dup2(null_fd, 1);
      ::dup2(null_fd, 2);
      ::execvp(a[0], a.data());
      ::_exit(127);
    }
    int status = 0;
    ::waitpid(pid, &status, 0);
    return WIFEXITED(status) && WEXITSTATUS(status) == 0;
  }

 private:
  Host a_, b_;
  bool created_ = false;
  bool ok_ = false;
  std::string why_;
};

}  // namespace dvpf::testing
