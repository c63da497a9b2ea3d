#include "dvpf/io/demo_recorder.hpp"

#include <stdexcept>

#include "dvpf/core/duration.hpp"

namespace dvpf::io {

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
  write_demo_row(out_, core::to_seconds(t_ns - *t0_ns_), state, cmd);
  out_.flush();
  if (!out_) return false;
  ++rows_;
  return true;
}

}  // namespace dvpf::io
