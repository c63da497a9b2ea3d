// Tests that run DVPF executables as child processes: a process with its own log file, and the
// group of a test's nodes.
#pragma once

#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "dvpf/testing/wait.hpp"

namespace dvpf::testing {

/// A node executable as a child process; stdout and stderr go to `log`. Killed (SIGKILL) by
/// the destructor if still running.
class NodeProcess {
 public:
  NodeProcess(std::string name, const std::vector<std::string>& args,
              const std::filesystem::path& log)
      : name_(std::move(name)), args_(args), log_(log) {
    pid_ = fork();
    if (pid_ == 0) {
      const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      dup2(fd, 1);
      dup2(fd, 2);
      std::vector<char*> argv;
      for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
      argv.push_back(nullptr);
      execv(argv[0], argv.data());
      _exit(127);
    }
  }
  ~NodeProcess() {
    if (pid_ > 0 && !exited_) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }
  NodeProcess(const NodeProcess&) = delete;
  NodeProcess& operator=(const NodeProcess&) = delete;

  const std::string& name() const { return name_; }
  /// The command line it was started with (argv[0] first) and its log file.
  const std::vector<std::string>& args() const { return args_; }
  const std::filesystem::path& log_path() const { return log_; }
  pid_t pid() const { return pid_; }
  bool alive() {
    if (exited_) return false;
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) == pid_) {
      exited_ = true;
      status_ = status;
    }
    return !exited_;
  }
  /// Sends `signal` (SIGINT by default), then waits; returns the exit status (128 + signal
  /// when killed by a signal, -1 when it did not exit within `timeout`).
  int stop(Clock::duration timeout, int signal = SIGINT) {
    if (alive()) kill(pid_, signal);
    if (!wait_until([&] { return !alive(); }, timeout)) return -1;
    return WIFEXITED(status_) ? WEXITSTATUS(status_) : 128 + WTERMSIG(status_);
  }
  /// SIGKILL without cleanup (a crashed node).
  void kill_hard() {
    if (alive()) kill(pid_, SIGKILL);
    wait_until([&] { return !alive(); }, std::chrono::seconds(5));
  }
  /// Every thread's stack of the running process (gdb in batch mode; "" when gdb is missing
  /// or the process is gone): for a test to print when a process hangs, so the hang can be
  /// diagnosed from the test log.
  std::string stacks() {
    if (!alive()) return "";
    const std::filesystem::path out = log_.string() + ".stacks";
    const std::string cmd = "gdb -p " + std::to_string(pid_) +
                            " -batch -nx -ex 'thread apply all bt' > '" + out.string() +
                            "' 2>&1 < /dev/null";
    if (std::system(cmd.c_str()) != 0) return "";
    std::ifstream in(out);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  std::string log() const {
    std::ifstream in(log_);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }

 private:
  std::string name_;
  std::vector<std::string> args_;
  std::filesystem::path log_;
  pid_t pid_ = -1;
  bool exited_ = false;
  int status_ = 0;
};

/// The node processes of one test: started in order, found by name, stopped last-started
/// first (the vehicle link, usually started first, goes last), their logs printed when the test
/// failed. Iterates over the processes as std::unique_ptr<NodeProcess>.
class NodeGroup {
 public:
  NodeProcess& start(std::string name, const std::vector<std::string>& args,
                     const std::filesystem::path& log) {
    nodes_.push_back(std::make_unique<NodeProcess>(std::move(name), args, log));
    return *nodes_.back();
  }
  /// Starts node `name` again with the command line it was started with, its output in `log`
  /// (a new file: the first run's log stays); the old process is killed (SIGKILL) first if it
  /// still runs. Keeps the node's place in the start order. Throws std::invalid_argument when
  /// no node of that name was started.
  NodeProcess& restart(const std::string& name, const std::filesystem::path& log) {
    for (auto& n : nodes_) {
      if (n->name() != name) continue;
      n->kill_hard();
      const std::vector<std::string> args = n->args();
      n = std::make_unique<NodeProcess>(name, args, log);
      return *n;
    }
    throw std::invalid_argument("NodeGroup::restart: no node named '" + name + "' was started");
  }
  /// nullptr when no node of that name was started.
  NodeProcess* find(const std::string& name) {
    for (auto& n : nodes_) {
      if (n->name() == name) return n.get();
    }
    return nullptr;
  }
  /// SIGINT to every node still running, last started first; each must exit 0 within
  /// `timeout` and have logged its counters ("stopped by signal").
  void expect_clean_stop(Clock::duration timeout) {
    for (auto it = nodes_.rbegin(); it != nodes_.rend(); ++it) {
      const int status = (*it)->stop(timeout);
      EXPECT_EQ(status, 0) << (*it)->name() << " did not exit cleanly on SIGINT";
      EXPECT_NE((*it)->log().find("stopped by signal"), std::string::npos)
          << (*it)->name() << " logged no counters at exit";
    }
  }
  /// For TearDown: stops whatever still runs (SIGINT, then SIGKILL by the destructor), prints
  /// every node's log when `print_logs` (the test failed), and forgets the nodes.
  void tear_down(bool print_logs, Clock::duration timeout = std::chrono::seconds(10)) {
    for (auto it = nodes_.rbegin(); it != nodes_.rend(); ++it) {
      if ((*it)->alive()) (*it)->stop(timeout);
    }
    if (print_logs) {
      for (auto& n : nodes_) std::cerr << "---- " << n->name() << " log ----\n" << n->log() << "\n";
    }
    nodes_.clear();
  }

  auto begin() { return nodes_.begin(); }
  auto end() { return nodes_.end(); }
  auto rbegin() { return nodes_.rbegin(); }
  auto rend() { return nodes_.rend(); }
  bool empty() const { return nodes_.empty(); }
  /// Forgets the nodes (a node still running is killed by its destructor).
  void clear() { nodes_.clear(); }

 private:
  std::vector<std::unique_ptr<NodeProcess>> nodes_;
};

}  // namespace dvpf::testing
