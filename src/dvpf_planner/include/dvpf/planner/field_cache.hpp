// The planner's field cache: the policy field it flies, kept on disk so a drone that reboots
// while the ground station is unreachable flies the field it had (planner parameter
// `field_cache`). The file is a section file (dvpf/io/section_file.hpp) with magic
// "DVPF-FIELD", version 2, holding a msg::PolicyField as it arrived:
//
//   | section          | dtype | dims   | content                                            |
//   |------------------|-------|--------|----------------------------------------------------|
//   | `lattice_bounds` | f64   | [3, 2] | (min_m, max_m) of x, y, z                          |
//   | `lattice_bins`   | i64   | [4]    | bins of x, y, z and yaw_bins                       |
//   | `version`        | i64   | [1]    | the field's version (as published, < 2^63)          |
//   | `stamp_ns`       | i64   | [1]    | its header stamp                                   |
//   | `values_per_cell`| i64   | [1]    | 8 or 10 (policy_field_codec.hpp)                   |
//   | `values`         | f32   | [N]    | the message's values, N = cells * values_per_cell  |
//   | `parameters`     | f64   | [7]    | dt_s, temperature, speed_prior_weight,             |
//   |                  |       |        | action_scale[4] (0: not given, as in the message)  |
//   | `limits`         | f64   | [4]    | PolicyField.limits: max_speed_xy_mps, max_speed_z_ |
//   |                  |       |        | mps, max_yaw_rate_radps, max_accel_mps2 (0: none)  |
//   | `provenance`     | i64   | [N]    | PolicyField.provenance in the text form of         |
//   |                  |       |        | msg_codec/provenance.hpp, one byte (0..255) each   |
//
// Version 1 files (no `limits`, no `provenance`) are read too: their field has neither, so the
// field checks refuse it unless field_check allows that (it is logged and counted).
// A cached field goes through the same decoding and checks as one from DDS before it flies.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "dvpf/msg/messages.hpp"

namespace dvpf::planner {

inline constexpr std::string_view kFieldCacheMagic = "DVPF-FIELD";
inline constexpr std::uint32_t kFieldCacheVersion = 2;

/// The file's bytes for `field` (frame_id is not kept: the planner's frame applies).
std::string encode_field_cache(const msg::PolicyField& field);
/// Decodes a cache file. Throws io::IoError naming `source` and the problem (wrong magic,
/// version, truncation, checksum, shapes that do not match the lattice, non-finite values).
msg::PolicyField decode_field_cache(std::string_view bytes, const std::string& source);

/// Atomic write (temporary file + rename). Throws io::IoError.
void save_field_cache(const std::filesystem::path& path, const msg::PolicyField& field);
/// Reads and decodes (at most planner::kMaxFieldCells cells). Throws io::IoError.
msg::PolicyField load_field_cache(const std::filesystem::path& path);

}  // namespace dvpf::planner
