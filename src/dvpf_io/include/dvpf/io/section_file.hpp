// The DVPF section file container: a small versioned binary format shared by every DVPF model
// file (DVPF-TRANSITION now, DVPF-POLICY later). A file kind is a magic string, a version and
// a schema of named typed arrays ("sections"); this header knows nothing about any schema.
//
// ## Layout (all integers little-endian, floats IEEE-754 little-endian)
//
//   offset  size   field
//   0       16     magic: ASCII kind name, NUL-padded (e.g. "DVPF-TRANSITION")
//   16      4      u32 version of the kind's schema
//   20      4      u32 section count S
//   then S sections, each:
//           16     name: ASCII, NUL-padded (1..15 characters, the rest all NUL)
//           4      u32 dtype: 1 = f64, 2 = f32, 3 = i64
//           4      u32 rank R (0..4; rank 0 is a scalar of one element)
//           8 R    u64 dims, outermost first (row-major payload)
//           n e    payload: n = prod(dims) elements of e = 8, 4 or 8 bytes
//           4      u32 CRC-32 (IEEE, as zlib) of the payload bytes
//   last    8      end tag "DVPF-END"
//
// Readers check the magic, the version against the versions they support, every size against
// the bytes that remain (so a truncated or corrupt header never causes a huge allocation), the
// CRCs, the end tag and that nothing follows it. Section names are unique. Schemas pick their
// sections by name and state dtype and dims; readers ignore sections they do not know (so a
// writer may add sections without a version bump; removing or changing one needs a new
// version, and the old version's fixture stays in test/fixtures).
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace dvpf::io {

enum class DType : std::uint32_t { kF64 = 1, kF32 = 2, kI64 = 3 };

/// One named typed array. `data` holds the values in host order once read.
struct Section {
  std::string name;
  DType dtype = DType::kF64;
  std::vector<std::uint64_t> dims;
  std::vector<double> f64;
  std::vector<float> f32;
  std::vector<std::int64_t> i64;

  std::uint64_t count() const;
};

/// Builds a section file in memory and writes it (atomically) to disk.
class SectionFileWriter {
 public:
  /// Throws std::invalid_argument when magic is empty or longer than 15 characters.
  SectionFileWriter(std::string magic, std::uint32_t version);

  /// Each add_* throws std::invalid_argument on a bad or duplicate name, rank > 4 or when
  /// values.size() != prod(dims).
  void add_f64(const std::string& name, std::vector<std::uint64_t> dims,
               std::span<const double> values);
  void add_f32(const std::string& name, std::vector<std::uint64_t> dims,
               std::span<const float> values);
  void add_i64(const std::string& name, std::vector<std::uint64_t> dims,
               std::span<const std::int64_t> values);

  /// The encoded file.
  std::string bytes() const;
  /// Writes bytes() via a temporary file and rename. Throws IoError.
  void write(const std::filesystem::path& path) const;

 private:
  void check(const std::string& name, const std::vector<std::uint64_t>& dims,
             std::size_t count) const;

  std::string magic_;
  std::uint32_t version_;
  std::vector<Section> sections_;
};

/// A decoded section file.
class SectionFile {
 public:
  static constexpr std::uint32_t kMaxRank = 4;

  /// Decodes `bytes`. Throws IoError naming `source` for a wrong magic (quoting what was
  /// found), a version not in `supported_versions`, truncation, a bad dtype or rank, a CRC
  /// mismatch, duplicate sections, a missing end tag or trailing bytes.
  static SectionFile parse(std::string_view bytes, const std::string& source,
                           std::string_view expected_magic,
                           std::span<const std::uint32_t> supported_versions);
  /// read_file + parse.
  static SectionFile read(const std::filesystem::path& path, std::string_view expected_magic,
                          std::span<const std::uint32_t> supported_versions);

  const std::string& source() const { return source_; }
  std::uint32_t version() const { return version_; }
  const std::vector<Section>& sections() const { return sections_; }
  /// The section or nullptr.
  const Section* find(std::string_view name) const;

  /// The section `name` with the given dtype and dims, with all values finite (f64/f32).
  /// Throws IoError naming the file and the section when it is missing, has another dtype or
  /// shape, or holds a non-finite value (quoting its flat index).
  const Section& require(std::string_view name, DType dtype,
                         const std::vector<std::uint64_t>& dims) const;

 private:
  std::string source_;
  std::uint32_t version_ = 0;
  std::vector<Section> sections_;
};

/// CRC-32 (IEEE 802.3 polynomial, reflected, as zlib's crc32).
std::uint32_t crc32(std::string_view bytes);

}  // namespace dvpf::io
