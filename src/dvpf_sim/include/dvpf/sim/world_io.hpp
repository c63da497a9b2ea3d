// World files in YAML: save and load, with errors that name the file and the field.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "dvpf/sim/world.hpp"

namespace dvpf::sim {

/// Serialises a world as YAML. Numbers use a fixed format, so equal worlds give equal bytes.
/// Layout (every key but `arena` optional):
///   name: str
///   arena: {min_m: [x, y, z], max_m: [x, y, z]}
///   start_m: [x, y, z]
///   goal: {center_m: [x, y, z], radius_m: r, color: [r, g, b]}
///   cylinders: [{center_xy_m: [x, y], radius_m, z_min_m, z_max_m, color: [r, g, b]}, ...]
///   cuboids: [{center_m: [x, y, z], half_extent_m: [x, y, z], color: [r, g, b]}, ...]
///   fans: [{position_m, direction, speed_mps, nozzle_radius_m, spread_rad, range_m,
///           gust_std_fraction, gust_time_constant_s}, ...]
std::string world_to_yaml(const World& world);

/// Parses YAML text. `source` names the input in error messages (a file name).
/// Throws FileFormatError "<source>: field '<path>': <problem>" for a missing, unknown or
/// mistyped field, and "<source>: YAML syntax error ..." for unparsable text. The result is
/// validated (World::validate), with validation errors rethrown as FileFormatError.
World world_from_yaml(std::string_view text, const std::string& source);

/// Writes world_to_yaml(world) to `path`. Throws SimError when the file cannot be written.
void save_world(const World& world, const std::filesystem::path& path);
/// Reads and parses a world file. Throws FileFormatError (see world_from_yaml), or when the
/// file cannot be opened.
World load_world(const std::filesystem::path& path);

}  // namespace dvpf::sim
