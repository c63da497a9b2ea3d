// Writes a demonstration as it is flown (the planner's expert mode) as demonstration CSV
// (dvpf/io/demonstration_csv.hpp, its one writer): header kDemoCsvHeader, one row per
// command: t in seconds since the first row, the observed state the command was computed from
// and the commanded velocity (world frame). Rows are flushed as they are written, so a killed
// planner leaves a readable file; times that do not increase are skipped (counted).
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>

#include "dvpf/core/lattice.hpp"
#include "dvpf/io/demonstration_csv.hpp"

namespace dvpf::io {

class DemoRecorder {
 public:
  /// Creates the folder and the file, writes the header. Throws std::runtime_error naming the
  /// file when it cannot be written.
  explicit DemoRecorder(const std::filesystem::path& path);
  /// Appends a row for the state observed at t_ns. Returns false when skipped (time not
  /// increasing) or the write failed.
  bool add(std::int64_t t_ns, const core::State4& state, const core::Velocity4& command);
  std::uint64_t rows() const { return rows_; }
  std::uint64_t skipped() const { return skipped_; }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
  std::ofstream out_;
  std::optional<std::int64_t> t0_ns_;
  std::int64_t last_ns_ = 0;
  std::uint64_t rows_ = 0;
  std::uint64_t skipped_ = 0;
};

}  // namespace dvpf::io
