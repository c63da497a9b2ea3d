// Leveled logging to stderr for DVPF executables (not for dvpf_core, which never logs).
//
//   dvpf::io::set_log_level(dvpf::io::parse_log_level("debug"));
//   dvpf::io::log_info("loaded ", n, " samples from ", path);
//
// Lines look like "[info] loaded 42 samples from a.csv". Thread-safe: one line is written
// at a time. The sink is stderr unless set_log_stream() redirects it (tests).
#pragma once

#include <ostream>
#include <sstream>
#include <string>
#include <string_view>

namespace dvpf::io {

enum class LogLevel { kDebug = 0, kInfo = 1, kWarn = 2, kError = 3 };

/// "debug", "info", "warn" (or "warning"), "error". Throws std::invalid_argument otherwise.
LogLevel parse_log_level(std::string_view name);
std::string_view log_level_name(LogLevel level);

/// Messages below `level` are dropped. Default: kInfo.
void set_log_level(LogLevel level);
LogLevel log_level();
inline bool log_enabled(LogLevel level) { return level >= log_level(); }

/// Redirects output; nullptr restores stderr. The stream must outlive its use.
void set_log_stream(std::ostream* stream);

/// Writes "[<level>] <message>\n" when enabled.
void log_message(LogLevel level, std::string_view message);

template <class... Args>
void log(LogLevel level, const Args&... args) {
  if (!log_enabled(level)) return;
  std::ostringstream out;
  (out << ... << args);
  log_message(level, out.str());
}
template <class... Args>
void log_debug(const Args&... args) {
  log(LogLevel::kDebug, args...);
}
template <class... Args>
void log_info(const Args&... args) {
  log(LogLevel::kInfo, args...);
}
template <class... Args>
void log_warn(const Args&... args) {
  log(LogLevel::kWarn, args...);
}
template <class... Args>
void log_error(const Args&... args) {
  log(LogLevel::kError, args...);
}

}  // namespace dvpf::io
