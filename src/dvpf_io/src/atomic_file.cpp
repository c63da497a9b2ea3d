#include "dvpf/io/atomic_file.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <system_error>

#include "dvpf/io/io_error.hpp"

namespace dvpf::io {

namespace {

IoError too_big(const std::filesystem::path& path, std::uint64_t n, std::uint64_t max_bytes) {
  return IoError({path.string()}, "is " + std::to_string(n) + " bytes, above the limit of " +
                                      std::to_string(max_bytes) + " bytes for this kind of file");
}

}  // namespace

void check_file_size(const std::filesystem::path& path, std::uint64_t max_bytes) {
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (!ec && size > max_bytes) throw too_big(path, size, max_bytes);
}

std::string read_file(const std::filesystem::path& path, std::uint64_t max_bytes) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw IoError({path.string()}, "is a directory, expected a file");
  }
  check_file_size(path, max_bytes);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError({path.string()}, std::string("cannot open: ") + std::strerror(errno));
  std::string bytes;
  char buf[1 << 16];
  while (in.read(buf, sizeof(buf)) || in.gcount() > 0) {
    bytes.append(buf, static_cast<std::size_t>(in.gcount()));
    if (bytes.size() > max_bytes)
      throw too_big(path, bytes.size(), max_bytes);  // a pipe, or a growing file
  }
  if (in.bad()) throw IoError({path.string()}, "read failed");
  return bytes;
}

void write_file_atomic(const std::filesystem::path& path, std::string_view bytes) {
  std::filesystem::path tmp = path;
  tmp += ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) {
      throw IoError({path.string()},
                    "cannot create temporary file '" + tmp.string() + "': " + std::strerror(errno));
    }
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.flush();
    if (!out) {
      out.close();
      std::error_code ignored;
      std::filesystem::remove(tmp, ignored);
      throw IoError({path.string()}, "write failed (disk full?)");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw IoError({path.string()}, "cannot rename temporary file into place: " + ec.message());
  }
}

}  // namespace dvpf::io
