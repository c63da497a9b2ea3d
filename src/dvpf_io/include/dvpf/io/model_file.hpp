// The DVPF-TRANSITION model file: a learned core::DynamicsModel on disk.
//
// A section file (see section_file.hpp) with magic "DVPF-TRANSITION", version 1, sections:
//
//   | section          | dtype | dims   | content                                             |
//   |------------------|-------|--------|-----------------------------------------------------|
//   | `lattice_bounds` | f64   | [3, 2] | (min_m, max_m) of x, y, z                           |
//   | `lattice_bins`   | i64   | [4]    | bins of x, y, z and yaw_bins                        |
//   | `dt_s`           | f64   | [1]    | filter step in seconds (> 0)                        |
//   | `action_scale`   | f64   | [4]    | nominal speeds vx_mps, vy_mps, vz_mps, yaw_rate_radps|
//   | `logits`         | f64   | [8, 81]| softmax logits per action (+x -x +y -y +z -z +yaw -yaw)|
//   |                  |       |        | and tap k = ((dyaw+1)*3 + dz+1)*9 + (dy+1)*3 + dx+1 |
//   | `speed_scaled`   | i64   | [1]    | optional: 1 when the kernels are speed scaled       |
//   |                  |       |        | (DynamicsModel::speed_scaled); absent means 0       |
//
// Values are stored exactly (f64), so save -> load reproduces the model bit for bit.
// A version-1 fixture lives in src/dvpf_io/test/fixtures/transition_v1.dvpf.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "dvpf/core/transition_model.hpp"
#include "dvpf/io/section_file.hpp"

namespace dvpf::io {

inline constexpr std::string_view kTransitionMagic = "DVPF-TRANSITION";
inline constexpr std::uint32_t kTransitionVersion = 1;

/// Encodes a model as DVPF-TRANSITION version 1 bytes.
std::string encode_dynamics_model(const core::DynamicsModel& model);
/// Decodes DVPF-TRANSITION bytes. Throws IoError naming `source` on a wrong magic, an
/// unsupported version, truncation, a checksum mismatch, missing sections, wrong sizes,
/// non-finite values, or a lattice / dt / scale that the core rejects.
core::DynamicsModel decode_dynamics_model(std::string_view bytes, const std::string& source);

/// Writes atomically (temporary file + rename). Throws IoError.
void save_dynamics_model(const std::filesystem::path& path, const core::DynamicsModel& model);
/// Throws IoError naming the file.
core::DynamicsModel load_dynamics_model(const std::filesystem::path& path);

/// Lattice sections shared with other model kinds (DVPF-POLICY): `lattice_bounds`, `lattice_bins`.
void add_lattice_sections(SectionFileWriter& writer, const core::LatticeSpec& spec);
/// Reads and validates the lattice sections. Throws IoError.
core::LatticeSpec read_lattice_sections(const SectionFile& file);

}  // namespace dvpf::io
