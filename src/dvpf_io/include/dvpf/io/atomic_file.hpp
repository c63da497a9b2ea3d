// Whole-file reads and crash-safe whole-file writes.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace dvpf::io {

/// Reads a whole file as bytes. Throws IoError naming the path when it cannot be opened or read.
std::string read_file(const std::filesystem::path& path);

/// Writes `bytes` to `path` atomically: to "<path>.tmp" in the same folder first, flushed and
/// closed, then renamed over `path`. Readers see the old file or the new one, never a partial
/// one. Throws IoError naming the path on any failure (the temporary file is removed).
void write_file_atomic(const std::filesystem::path& path, std::string_view bytes);

}  // namespace dvpf::io
