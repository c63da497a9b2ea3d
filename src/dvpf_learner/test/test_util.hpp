// Shared by the learner tests: a horizontal circle demonstration CSV and a small lattice config
// (17 x 17 x 3 x 8, so training takes milliseconds) for the service tests, and JSON compaction.
#pragma once

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>


namespace dvpf::learner::testing {

/// A 1.5 m circle at 0.8 m altitude, 0.8 rad/s, yaw tangent, sampled at 100 Hz:
/// rows k = 0 .. samples of `t,x,y,z,yaw`.
inline void write_circle_csv(const std::filesystem::path& path, int samples) {
  constexpr double kPi = std::numbers::pi;
  std::ofstream csv(path);
  csv << "t,x,y,z,yaw\n";
  for (int k = 0; k <= samples; ++k) {
    const double t = 0.01 * k, phi = 0.8 * t;
    csv << t << ',' << 1.5 * std::cos(phi) << ',' << 1.5 * std::sin(phi) << ",0.8,"
        << std::remainder(phi + kPi / 2.0, 2.0 * kPi) << '\n';
  }
}

/// A DvpfConfig YAML with the small lattice and `epochs` transition-training epochs.
inline void write_small_config(const std::filesystem::path& path, int epochs) {
  std::ofstream(path) << "lattice:\n  x: {min_m: -2.0, max_m: 2.0, bins: 17}\n"
                         "  y: {min_m: -2.0, max_m: 2.0, bins: 17}\n"
                         "  z: {min_m: 0.4, max_m: 1.2, bins: 3}\n"
                         "  yaw_bins: 8\ntraining: {epochs: "
                      << epochs << "}\n";
}

/// JSON text without whitespace (the writer pretty-prints), for regex checks.
inline std::string compact(const std::string& json) {
  std::string out;
  for (char c : json) {
    if (c != ' ' && c != '\n') out += c;
  }
  return out;
}

}  // namespace dvpf::learner::testing
