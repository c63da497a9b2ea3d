#include "dvpf/launch/launcher.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <map>
#include <optional>
#include <sstream>
#include <string>

#include "dvpf/io/log.hpp"
#include "dvpf/io/stop_signal.hpp"

extern char** environ;

namespace dvpf::launch {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

void write_all(int fd, std::string_view s) {
  while (!s.empty()) {
    const ssize_t n = ::write(fd, s.data(), s.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      return;
    }
    s.remove_prefix(static_cast<std::size_t>(n));
  }
}

template <class... Args>
void say(io::LogLevel level, const Args&... args) {
  if (!io::log_enabled(level)) return;
  std::ostringstream out;
  out << "[launch] ";
  if (level == io::LogLevel::kWarn) out << "warning: ";
  if (level == io::LogLevel::kError) out << "error: ";
  (out << ... << args);
  out << '\n';
  write_all(2, out.str());
}

std::string describe_status(int status) {
  if (WIFEXITED(status)) return "exited with status " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    const char* name = strsignal(sig);
    return "was killed by signal " + std::to_string(sig) + " (" + (name ? name : "?") + ")";
  }
  return "ended with wait status " + std::to_string(status);
}

// One output stream of a child: lines are prefixed and copied to `target_fd`.
struct Stream {
  int fd = -1;
  int target_fd = 1;
  std::string prefix;
  std::string buffer;

  void emit_lines(bool flush_partial) {
    std::size_t start = 0;
    std::string out;
    for (;;) {
      const std::size_t nl = buffer.find('\n', start);
      if (nl == std::string::npos) break;
      out += prefix;
      out.append(buffer, start, nl - start + 1);
      start = nl + 1;
    }
    buffer.erase(0, start);
    if ((flush_partial || buffer.size() > 65536) && !buffer.empty()) {
      out += prefix + buffer + "\n";
      buffer.clear();
    }
    if (!out.empty()) write_all(target_fd, out);
  }
  // Reads what is available; closes at EOF. Returns false once closed.
  bool pump() {
    if (fd < 0) return false;
    char chunk[16384];
    for (;;) {
      const ssize_t n = ::read(fd, chunk, sizeof chunk);
      if (n > 0) {
        buffer.append(chunk, static_cast<std::size_t>(n));
        emit_lines(false);
        continue;
      }
      if (n < 0 && errno == EINTR) continue;
      if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) return true;
      close_stream();  // EOF or error
      return false;
    }
  }
  void close_stream() {
    if (fd < 0) return;
    emit_lines(true);
    ::close(fd);
    fd = -1;
  }
};

struct Proc {
  const NodeSpec* spec = nullptr;
  fs::path exe;
  std::vector<std::string> argv;
  std::vector<std::string> envp;
  pid_t pid = -1;  // also the process group id
  bool running = false;
  bool done = false;  // exited and will not be restarted
  int respawns = 0;
  std::optional<Clock::time_point> respawn_at;
  Stream out;
  Stream err;
};

std::vector<std::string> environment_for(const LaunchFile& file, const NodeSpec& node) {
  std::map<std::string, std::string> env;
  for (char** e = environ; e != nullptr && *e != nullptr; ++e) {
    const std::string kv(*e);
    const auto eq = kv.find('=');
    if (eq != std::string::npos) env[kv.substr(0, eq)] = kv.substr(eq + 1);
  }
  for (const auto& [k, v] : file.env) env[k] = v;
  for (const auto& [k, v] : node.env) env[k] = v;
  if (const auto& dds = node.dds ? node.dds : file.dds) env["DVPF_DDS"] = *dds;
  if (const auto& d = node.domain_id ? node.domain_id : file.domain_id) {
    env["DVPF_DOMAIN_ID"] = std::to_string(*d);
  }
  std::vector<std::string> out;
  for (const auto& [k, v] : env) out.push_back(k + "=" + v);
  return out;
}

bool spawn(Proc& p) {
  int out[2];
  int err[2];
  if (pipe2(out, O_CLOEXEC) != 0) return false;
  if (pipe2(err, O_CLOEXEC) != 0) {
    ::close(out[0]);
    ::close(out[1]);
    return false;
  }
  std::vector<char*> argv;
  for (std::string& a : p.argv) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::vector<char*> envp;
  for (std::string& e : p.envp) envp.push_back(e.data());
  envp.push_back(nullptr);
  const std::string exec_failed = "dvpf_launch: cannot execute " + p.exe.string() + "\n";
  const pid_t parent = getpid();

  const pid_t pid = fork();
  if (pid < 0) {
    for (int fd : {out[0], out[1], err[0], err[1]}) ::close(fd);
    return false;
  }
  if (pid == 0) {
    // Child: async-signal-safe calls only.
    setpgid(0, 0);
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(126);
    struct sigaction dfl {};
    dfl.sa_handler = SIG_DFL;
    sigaction(SIGINT, &dfl, nullptr);
    sigaction(SIGTERM, &dfl, nullptr);
    sigaction(SIGPIPE, &dfl, nullptr);
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, nullptr);
    const int devnull = open("/dev/null", O_RDONLY);
    if (devnull >= 0) dup2(devnull, 0);
    dup2(out[1], 1);
    dup2(err[1], 2);
    execve(argv[0], argv.data(), envp.data());
    const ssize_t ignored = ::write(2, exec_failed.data(), exec_failed.size());
    (void)ignored;
    _exit(127);
  }
  setpgid(pid, pid);  // also in the parent: no race with kill(-pid)
  ::close(out[1]);
  ::close(err[1]);
  fcntl(out[0], F_SETFL, fcntl(out[0], F_GETFL) | O_NONBLOCK);
  fcntl(err[0], F_SETFL, fcntl(err[0], F_GETFL) | O_NONBLOCK);
  p.out.close_stream();
  p.err.close_stream();
  p.out.fd = out[0];
  p.err.fd = err[0];
  p.pid = pid;
  p.running = true;
  return true;
}

}  // namespace

std::vector<std::string> command_line(const NodeSpec& node, const fs::path& exe) {
  std::vector<std::string> argv{exe.string()};
  argv.insert(argv.end(), node.args.begin(), node.args.end());
  if (!node.params.empty()) {
    argv.push_back("--params");
    argv.push_back(node.params.string());
  }
  return argv;
}

int run(const LaunchFile& file, const std::vector<fs::path>& executables, double stop_timeout_s) {
  const double timeout_s = stop_timeout_s >= 0.0 ? stop_timeout_s : file.stop_timeout_s;
  const std::string title = file.name.empty() ? file.source.filename().string() : file.name;
  std::vector<Proc> procs(file.nodes.size());
  for (std::size_t i = 0; i < procs.size(); ++i) {
    Proc& p = procs[i];
    p.spec = &file.nodes[i];
    p.exe = executables.at(i);
    p.argv = command_line(*p.spec, p.exe);
    p.envp = environment_for(file, *p.spec);
    p.out.prefix = "[" + p.spec->name + "] ";
    p.out.target_fd = 1;
    p.err.prefix = p.out.prefix;
    p.err.target_fd = 2;
  }

  bool stopping = false;
  bool killed = false;
  int exit_code = kExitStopped;
  Clock::time_point kill_at;
  std::vector<std::string> needed_kill;

  const auto begin_stop = [&](int code, const std::string& why) {
    if (stopping) return;
    stopping = true;
    exit_code = code;
    say(code == kExitStopped ? io::LogLevel::kInfo : io::LogLevel::kError, why,
        ": stopping all nodes (SIGINT, SIGKILL after ", timeout_s, " s)");
    for (Proc& p : procs) {
      p.respawn_at.reset();
      if (p.pid > 0) ::kill(-p.pid, SIGINT);
    }
    kill_at = Clock::now() +
              std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout_s));
  };

  const auto start = [&](Proc& p) {
    if (!spawn(p)) {
      begin_stop(kExitNodeDied,
                 "node '" + p.spec->name + "' could not be started: " + std::strerror(errno));
      p.done = true;
      return;
    }
    say(io::LogLevel::kInfo, "started '", p.spec->name, "' (pid ", p.pid, "): ", p.exe.string());
  };

  say(io::LogLevel::kInfo, "launching ", procs.size(), " node(s) of ", title);
  for (Proc& p : procs) {
    if (stopping) break;
    start(p);
  }

  std::vector<pollfd> fds;
  std::vector<Stream*> streams;
  for (;;) {
    fds.clear();
    streams.clear();
    for (Proc& p : procs) {
      for (Stream* s : {&p.out, &p.err}) {
        if (s->fd >= 0) {
          fds.push_back({s->fd, POLLIN, 0});
          streams.push_back(s);
        }
      }
    }
    const int ready = ::poll(fds.data(), fds.size(), 20);
    if (ready > 0) {
      for (std::size_t i = 0; i < fds.size(); ++i) {
        if (fds[i].revents != 0) streams[i]->pump();
      }
    }

    // Exits.
    for (Proc& p : procs) {
      if (!p.running) continue;
      int status = 0;
      const pid_t r = ::waitpid(p.pid, &status, WNOHANG);
      if (r != p.pid) continue;
      p.running = false;
      p.out.pump();
      p.err.pump();
      const std::string how = describe_status(status);
      if (stopping) {
        say(io::LogLevel::kInfo, "node '", p.spec->name, "' ", how);
        p.done = true;
        continue;
      }
      const bool clean = WIFEXITED(status) && WEXITSTATUS(status) == 0;
      if (p.spec->oneshot && clean) {
        say(io::LogLevel::kInfo, "node '", p.spec->name, "' finished (", how, ")");
        p.done = true;
      } else if (p.spec->respawn && p.respawns < p.spec->respawn_limit) {
        ++p.respawns;
        say(io::LogLevel::kWarn, "node '", p.spec->name, "' ", how, "; respawning in ",
            p.spec->respawn_delay_s, " s (respawn ", p.respawns, " of ", p.spec->respawn_limit,
            ")");
        p.respawn_at = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                          std::chrono::duration<double>(p.spec->respawn_delay_s));
      } else {
        p.done = true;
        std::string why = "node '" + p.spec->name + "' " + how;
        if (p.spec->respawn) {
          why += " (respawn limit " + std::to_string(p.spec->respawn_limit) + " reached)";
        }
        begin_stop(kExitNodeDied, why);
      }
    }

    if (!stopping && io::stop_requested()) {
      begin_stop(kExitStopped, std::string("received ") + strsignal(io::stop_signal()));
    }

    const auto now = Clock::now();
    if (!stopping) {
      for (Proc& p : procs) {
        if (p.respawn_at && now >= *p.respawn_at) {
          p.respawn_at.reset();
          start(p);
        }
      }
    }

    bool any_running = false;
    bool any_pending = false;
    for (const Proc& p : procs) {
      any_running = any_running || p.running;
      any_pending = any_pending || p.respawn_at.has_value();
    }
    if (!any_running && !any_pending) {
      if (!stopping) say(io::LogLevel::kInfo, "every node finished");
      break;
    }
    if (stopping && !killed && now >= kill_at) {
      killed = true;
      for (Proc& p : procs) {
        if (!p.running) continue;
        needed_kill.push_back(p.spec->name);
        say(io::LogLevel::kWarn, "node '", p.spec->name, "' did not stop within ", timeout_s,
            " s: SIGKILL");
        ::kill(-p.pid, SIGKILL);
      }
    }
  }

  // Leftovers of each node's process group (e.g. a shell's children), then the last output.
  for (Proc& p : procs) {
    if (p.pid > 0 && ::kill(-p.pid, 0) == 0) ::kill(-p.pid, SIGKILL);
  }
  const auto drain_until = Clock::now() + std::chrono::milliseconds(200);
  for (Proc& p : procs) {
    for (Stream* s : {&p.out, &p.err}) {
      while (s->fd >= 0 && Clock::now() < drain_until) {
        pollfd f{s->fd, POLLIN, 0};
        if (::poll(&f, 1, 10) > 0) s->pump();
      }
      s->close_stream();
    }
  }
  if (!needed_kill.empty() && exit_code == kExitStopped) exit_code = kExitNodeDied;
  say(exit_code == kExitStopped ? io::LogLevel::kInfo : io::LogLevel::kError,
      "exiting with status ", exit_code);
  return exit_code;
}

}  // namespace dvpf::launch
