// Progress lines for long loops: "<label> 3/30 (10%) <detail> [1.2 s, eta 10.8 s]" at info
// level through dvpf/io/log.hpp.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <string_view>

namespace dvpf::io {

class ProgressLine {
 public:
  /// `now_s` returns seconds on a monotonic clock; the default is std::chrono::steady_clock
  /// (inject a fake one in tests).
  ProgressLine(std::string label, std::size_t total, std::function<double()> now_s = {});

  /// Logs one line for `done` of `total` items with an optional detail (e.g. "loss=0.12").
  void update(std::size_t done, std::string_view detail = {});
  /// The line update() would log, without logging it.
  std::string format(std::size_t done, std::string_view detail) const;
  /// Seconds since construction.
  double elapsed_s() const;

 private:
  std::string label_;
  std::size_t total_;
  std::function<double()> now_s_;
  double start_s_;
};

/// Seconds on std::chrono::steady_clock (the default clock of ProgressLine).
double steady_now_s();

}  // namespace dvpf::io
