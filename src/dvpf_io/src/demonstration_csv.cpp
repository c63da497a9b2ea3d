#include "dvpf/io/demonstration_csv.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "dvpf/io/atomic_file.hpp"
#include "dvpf/io/io_error.hpp"

namespace dvpf::io {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) {
    s.remove_suffix(1);
  }
  return s;
}

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    if (comma == std::string_view::npos) {
      fields.push_back(line.substr(start));
      break;
    }
    fields.push_back(line.substr(start, comma - start));
    start = comma + 1;
  }
  return fields;
}

// Logical column ids in the order they are stored.
enum Col { kT = 0, kX, kY, kZ, kYaw, kVx, kVy, kVz, kYawRate, kNumCols };
constexpr std::array<std::string_view, kNumCols> kColNames = {"t",  "x",  "y",  "z",       "yaw",
                                                              "vx", "vy", "vz", "yaw_rate"};

int column_id(const std::string& name) {
  if (name == "t" || name == "t_s" || name == "t_est_s") return kT;
  for (int c = 1; c < kNumCols; ++c) {
    if (name == kColNames[static_cast<std::size_t>(c)]) return c;
  }
  return -1;
}

}  // namespace

void write_demo_row(std::ostream& out, double t_s, const core::State4& s,
                    const core::Velocity4& v) {
  // + 0.0 turns -0 into 0 (no "-0" in the files); every other value is unchanged.
  char line[512];
  const int n =
      std::snprintf(line, sizeof(line), "%.9f,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n",
                    t_s + 0.0, s[0] + 0.0, s[1] + 0.0, s[2] + 0.0, s[3] + 0.0, v[0] + 0.0,
                    v[1] + 0.0, v[2] + 0.0, v[3] + 0.0);
  out.write(line, n);
}

void unwrap_angles(std::span<double> a) {
  for (std::size_t i = 1; i < a.size(); ++i) {
    double d = std::remainder(a[i] - a[i - 1], core::kTwoPi);  // in [-pi, pi]
    if (d <= -core::kPi) d += core::kTwoPi;                    // (-pi, pi]
    a[i] = a[i - 1] + d;
  }
}

RawTrajectory parse_demonstration_csv(std::string_view text, const std::string& source) {
  RawTrajectory raw;
  raw.source = source;
  std::array<int, kNumCols> field_of{};  // logical column -> field index (-1 absent)
  field_of.fill(-1);
  std::vector<std::string> header;
  std::size_t line_no = 0;
  std::size_t pos = 0;
  bool have_header = false;
  bool have_command = false;
  std::vector<double> yaw;
  while (pos <= text.size()) {
    if (pos == text.size()) break;
    std::size_t nl = text.find('\n', pos);
    if (nl == std::string_view::npos) nl = text.size();
    const std::string_view line = trim(text.substr(pos, nl - pos));
    pos = nl + 1;
    ++line_no;
    if (line.empty() || line.front() == '#') continue;
    const std::vector<std::string_view> fields = split(line);
    if (!have_header) {
      have_header = true;
      for (std::size_t f = 0; f < fields.size(); ++f) {
        std::string name = lower(trim(fields[f]));
        const int id = column_id(name);
        if (id >= 0) {
          const auto ids = static_cast<std::size_t>(id);
          if (field_of[ids] >= 0) {
            throw IoError({source, line_no, f + 1, name},
                          "duplicate column: '" + header[static_cast<std::size_t>(field_of[ids])] +
                              "' and '" + name + "' both give " + std::string(kColNames[ids]));
          }
          field_of[ids] = static_cast<int>(f);
        }
        header.push_back(std::move(name));
      }
      std::string missing;
      for (int c = kT; c <= kYaw; ++c) {
        if (field_of[static_cast<std::size_t>(c)] < 0) {
          missing += (missing.empty() ? "" : ", ");
          missing +=
              c == kT ? "t (or t_s, t_est_s)" : std::string(kColNames[static_cast<std::size_t>(c)]);
        }
      }
      if (!missing.empty()) {
        throw IoError({source, line_no}, "missing required column(s): " + missing);
      }
      for (int c = kVx; c <= kYawRate; ++c) {
        raw.commanded[static_cast<std::size_t>(c - kVx)] =
            field_of[static_cast<std::size_t>(c)] >= 0;
      }
      have_command = raw.has_command();
      continue;
    }
    if (fields.size() != header.size()) {
      std::ostringstream msg;
      msg << "expected " << header.size() << " fields as in the header, got " << fields.size();
      throw IoError({source, line_no}, msg.str());
    }
    std::array<double, kNumCols> v{};
    for (int c = 0; c < kNumCols; ++c) {
      const int f = field_of[static_cast<std::size_t>(c)];
      if (f < 0) continue;
      const auto fi = static_cast<std::size_t>(f);
      const std::string_view s = trim(fields[fi]);
      double value = 0.0;
      const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
      const ErrorLocation loc{source, line_no, fi + 1, header[fi]};
      if (s.empty()) throw IoError(loc, "empty field");
      if (ec == std::errc::result_out_of_range) {
        throw IoError(loc, "number out of range '" + std::string(s) + "'");
      }
      if (ec != std::errc() || end != s.data() + s.size()) {
        throw IoError(loc, "malformed number '" + std::string(s) + "'");
      }
      if (!std::isfinite(value)) {
        throw IoError(loc, "non-finite value '" + std::string(s) + "'");
      }
      // As msg::validate: positions, angles and velocities beyond 1e6 (m, rad, m/s, rad/s) are
      // absurd and would overflow the resampling's differences. Times are bounded by the
      // resampling limit (kMaxResampledSteps) instead: epoch times are fine.
      if (c != kT && std::abs(value) > kMaxCsvMagnitude) {
        std::ostringstream msg;
        msg << "absurd magnitude '" << s << "' (above " << kMaxCsvMagnitude << ")";
        throw IoError(loc, msg.str());
      }
      v[static_cast<std::size_t>(c)] = value;
    }
    if (!raw.t_s.empty() && !(v[kT] > raw.t_s.back())) {
      std::ostringstream msg;
      msg.precision(17);
      msg << "time not strictly increasing: " << v[kT] << " after " << raw.t_s.back();
      throw IoError({source, line_no, static_cast<std::size_t>(field_of[kT]) + 1,
                     header[static_cast<std::size_t>(field_of[kT])]},
                    msg.str());
    }
    raw.t_s.push_back(v[kT]);
    raw.state.emplace_back(v[kX], v[kY], v[kZ], v[kYaw]);
    yaw.push_back(v[kYaw]);
    if (have_command) raw.command.emplace_back(v[kVx], v[kVy], v[kVz], v[kYawRate]);
  }
  if (!have_header) throw IoError({source}, "empty file: no header line");
  if (raw.t_s.size() < 2) {
    throw IoError({source}, raw.t_s.empty() ? "no data rows after the header"
                                            : "only one data row; at least two are needed");
  }
  unwrap_angles(yaw);
  for (std::size_t i = 0; i < yaw.size(); ++i) raw.state[i][3] = yaw[i];
  return raw;
}

RawTrajectory read_demonstration_csv(const std::filesystem::path& path) {
  return parse_demonstration_csv(read_file(path, kMaxDemonstrationFileBytes), path.string());
}

core::Demonstration resample(const RawTrajectory& raw, const CsvImportOptions& options) {
  const double dt = options.dt_s;
  if (!(dt > 0.0) || !std::isfinite(dt)) {
    std::ostringstream msg;
    msg << "resampling step dt_s must be finite and > 0 (got " << dt << ")";
    throw IoError({raw.source}, msg.str());
  }
  const std::size_t n = raw.t_s.size();
  if (n < 2 || raw.state.size() != n || (raw.has_command() && raw.command.size() != n)) {
    throw IoError({raw.source}, "trajectory needs at least two rows of equal length");
  }
  const double t0 = raw.t_s.front();
  const double span = raw.t_s.back() - t0;
  // Resource limit (found by ./dvpf fuzz csv: a time of 1e303 overflowed the step count, a
  // time of 1e9 s would allocate gigabytes): at most kMaxResampledSteps steps.
  const double steps_real = std::floor(span / dt + 1e-9);
  if (!(steps_real <= static_cast<double>(kMaxResampledSteps))) {
    std::ostringstream msg;
    msg << "trajectory spans " << span << " s: more than the limit of " << kMaxResampledSteps
        << " steps of " << dt << " s (a time column in the wrong unit?)";
    throw IoError({raw.source}, msg.str());
  }
  // Tolerate rounding so a trajectory of exactly K steps keeps its last sample.
  const auto steps = static_cast<std::size_t>(steps_real);
  if (steps < 1) {
    std::ostringstream msg;
    msg << "trajectory spans " << span << " s, less than one step of " << dt << " s";
    throw IoError({raw.source}, msg.str());
  }
  core::Demonstration demo;
  demo.name = raw.source;
  demo.dt_s = dt;
  demo.state.reserve(steps + 1);
  demo.action.reserve(steps);
  // Linear interpolation of the states; i is the segment [t_i, t_{i+1}] holding t.
  std::size_t i = 0;
  for (std::size_t k = 0; k <= steps; ++k) {
    const double t = std::min(t0 + static_cast<double>(k) * dt, raw.t_s.back());
    while (i + 2 < n && raw.t_s[i + 1] <= t) ++i;
    const double w = std::clamp((t - raw.t_s[i]) / (raw.t_s[i + 1] - raw.t_s[i]), 0.0, 1.0);
    demo.state.push_back((1.0 - w) * raw.state[i] + w * raw.state[i + 1]);
  }
  for (std::size_t k = 0; k < steps; ++k) {
    demo.action.push_back((demo.state[k + 1] - demo.state[k]) / dt);
  }
  demo.commanded = raw.commanded[0] && raw.commanded[1] && raw.commanded[2];
  if (!raw.has_command()) return demo;
  const std::vector<core::Velocity4>& cmd = raw.command;
  // Row j holds its command over [t_j, t_{j+1}) (the last row beyond).
  std::size_t j = 0;
  for (std::size_t k = 0; k < steps; ++k) {
    const double a = t0 + static_cast<double>(k) * dt;
    const double b = a + dt;
    while (j + 1 < n && raw.t_s[j + 1] <= a) ++j;
    core::Velocity4 value = cmd[j];
    if (options.command_sampling == CommandSampling::kStepAverage) {
      core::Velocity4 sum = core::Velocity4::Zero();
      for (std::size_t r = j; r < n; ++r) {
        const double lo = std::max(a, raw.t_s[r]);
        const double hi = r + 1 < n ? std::min(b, raw.t_s[r + 1]) : b;
        if (hi > lo) sum += (hi - lo) * cmd[r];
        if (r + 1 >= n || raw.t_s[r + 1] >= b) break;
      }
      value = sum / dt;
    }
    for (int c = 0; c < 4; ++c) {
      if (raw.commanded[static_cast<std::size_t>(c)]) demo.action[k][c] = value[c];
    }
  }
  return demo;
}

core::Demonstration load_demonstration_csv(const std::filesystem::path& path,
                                           const CsvImportOptions& options) {
  core::Demonstration demo = resample(read_demonstration_csv(path), options);
  demo.name = path.stem().string();
  return demo;
}

}  // namespace dvpf::io
