#include "dvpf/io/demo_recorder.hpp"

#include <cstdio>
#include <stdexcept>

namespace dvpf::io {

std::string format_demo_row(double t_s, const core::State4& s, const core::Velocity4& v) {
  char buf[512];
  std::snprintf(buf, sizeof(buf), "%.9f,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g", t_s, s[0],
                s[1], s[2], s[3], v[0], v[1], v[2], v[3]);
  return buf;
}

DemoRecorder::DemoRecorder(const std::filesystem::path& path) : path_(path) {
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  out_.open(path, std::ios::out | std::ios::trunc);
  if (!out_) throw std::runtime_error(path.string() + ": cannot write the demonstration file");
  out_ << kDemoCsvHeader << '\n' << std::flush;
}

bool DemoRecorder::add(std::int64_t t_ns, const core::State4& state, const core::Velocity4& cmd) {
  if (!t0_ns_) {
    t0_ns_ = t_ns;
  } else if (t_ns <= last_ns_) {
    ++skipped_;
    return false;
  }
  if (!state.allFinite() || !cmd.allFinite()) {
    ++skipped_;
    return false;
  }
  last_ns_ = t_ns;
  out_ << format_demo_row(static_cast<double>(t_ns - *t0_ns_) * 1e-9, state, cmd) << '\n'
       << std::flush;
  if (!out_) return false;
  ++rows_;
  return true;
}

}  // namespace dvpf::io
