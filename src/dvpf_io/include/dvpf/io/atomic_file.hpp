// Whole-file reads and crash-safe whole-file writes.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace dvpf::io {

/// The largest input file of each kind read whole (a larger one is an error naming the file and
/// the limit, before anything is allocated for it; docs/ARCHITECTURE.md "Resource limits").
inline constexpr std::uint64_t kMaxFileBytes = std::uint64_t{1} << 30;                 ///< 1 GiB
inline constexpr std::uint64_t kMaxDemonstrationFileBytes = std::uint64_t{256} << 20;  ///< 256 MiB
inline constexpr std::uint64_t kMaxConfigFileBytes = std::uint64_t{16} << 20;          ///< 16 MiB

/// Throws IoError naming the path when the file holds more than max_bytes (nothing is read; a
/// file whose size cannot be read passes: opening it will say why).
void check_file_size(const std::filesystem::path& path, std::uint64_t max_bytes);

/// Reads a whole file as bytes. Throws IoError naming the path when it cannot be opened or read,
/// or when it holds more than max_bytes.
std::string read_file(const std::filesystem::path& path, std::uint64_t max_bytes = kMaxFileBytes);

/// Writes `bytes` to `path` atomically: to "<path>.tmp" in the same folder first, flushed and
/// closed, then renamed over `path`. Readers see the old file or the new one, never a partial
/// one. Throws IoError naming the path on any failure (the temporary file is removed).
void write_file_atomic(const std::filesystem::path& path, std::string_view bytes);

}  // namespace dvpf::io
