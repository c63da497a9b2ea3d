#include "dvpf/io/progress.hpp"

#include <chrono>
#include <cstdio>

#include "dvpf/io/log.hpp"

namespace dvpf::io {

double steady_now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

ProgressLine::ProgressLine(std::string label, std::size_t total, std::function<double()> now_s)
    : label_(std::move(label)),
      total_(total),
      now_s_(now_s ? std::move(now_s) : std::function<double()>(steady_now_s)),
      start_s_(now_s_()) {}

double ProgressLine::elapsed_s() const { return now_s_() - start_s_; }

std::string ProgressLine::format(std::size_t done, std::string_view detail) const {
  const double elapsed = elapsed_s();
  char buf[160];
  if (total_ > 0) {
    const double frac = static_cast<double>(done) / static_cast<double>(total_);
    const double eta = done > 0 ? elapsed * (1.0 - frac) / frac : 0.0;
    std::snprintf(buf, sizeof(buf), " %zu/%zu (%.0f%%)", done, total_, 100.0 * frac);
    std::string line = label_ + buf;
    if (!detail.empty()) line += ' ' + std::string(detail);
    std::snprintf(buf, sizeof(buf), " [%.1f s, eta %.1f s]", elapsed, eta);
    return line + buf;
  }
  std::snprintf(buf, sizeof(buf), " %zu", done);
  std::string line = label_ + buf;
  if (!detail.empty()) line += ' ' + std::string(detail);
  std::snprintf(buf, sizeof(buf), " [%.1f s]", elapsed);
  return line + buf;
}

void ProgressLine::update(std::size_t done, std::string_view detail) {
  if (log_enabled(LogLevel::kInfo)) log_message(LogLevel::kInfo, format(done, detail));
}

}  // namespace dvpf::io
