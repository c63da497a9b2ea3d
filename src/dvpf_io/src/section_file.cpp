#include "dvpf/io/section_file.hpp"

#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <sstream>
#include <stdexcept>

#include "dvpf/io/atomic_file.hpp"
#include "dvpf/io/io_error.hpp"

namespace dvpf::io {
namespace {

constexpr std::size_t kNameBytes = 16;
constexpr std::string_view kEndTag = "DVPF-END";

std::size_t dtype_size(DType t) { return t == DType::kF32 ? 4 : 8; }

const char* dtype_name(DType t) {
  switch (t) {
    case DType::kF64:
      return "f64";
    case DType::kF32:
      return "f32";
    case DType::kI64:
      return "i64";
  }
  return "?";
}

std::string dims_text(const std::vector<std::uint64_t>& dims) {
  std::ostringstream out;
  out << '[';
  for (std::size_t i = 0; i < dims.size(); ++i) out << (i ? "," : "") << dims[i];
  out << ']';
  return out.str();
}

// Printable rendering of untrusted bytes for messages.
std::string printable(std::string_view s) {
  std::string out;
  for (char c : s) {
    if (c == '\0') break;
    const auto u = static_cast<unsigned char>(c);
    if (u >= 0x20 && u < 0x7f) {
      out += c;
    } else {
      static constexpr char kHex[] = "0123456789abcdef";
      out += "\\x";
      out += kHex[u >> 4];
      out += kHex[u & 15];
    }
  }
  return out;
}

void put_u32(std::string& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out += static_cast<char>((v >> (8 * i)) & 0xff);
}
void put_u64(std::string& out, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) out += static_cast<char>((v >> (8 * i)) & 0xff);
}
void put_name(std::string& out, std::string_view name) {
  std::string padded(name);
  padded.resize(kNameBytes, '\0');
  out += padded;
}

class Cursor {
 public:
  Cursor(std::string_view bytes, const std::string& source) : b_(bytes), source_(source) {}

  std::size_t offset() const { return pos_; }
  std::size_t remaining() const { return b_.size() - pos_; }

  std::string_view take(std::size_t n, const std::string& what) {
    if (n > remaining()) {
      std::ostringstream msg;
      msg << "truncated: needs " << n << " bytes for " << what << " at byte " << pos_ << ", only "
          << remaining() << " left";
      throw IoError({source_}, msg.str());
    }
    const std::string_view s = b_.substr(pos_, n);
    pos_ += n;
    return s;
  }
  std::uint32_t u32(const std::string& what) {
    const std::string_view s = take(4, what);
    std::uint32_t v = 0;
    for (int i = 3; i >= 0; --i)
      v = (v << 8) | static_cast<unsigned char>(s[static_cast<std::size_t>(i)]);
    return v;
  }
  std::uint64_t u64(const std::string& what) {
    const std::string_view s = take(8, what);
    std::uint64_t v = 0;
    for (int i = 7; i >= 0; --i)
      v = (v << 8) | static_cast<unsigned char>(s[static_cast<std::size_t>(i)]);
    return v;
  }

 private:
  std::string_view b_;
  const std::string& source_;
  std::size_t pos_ = 0;
};

std::uint64_t le64(const char* p) {
  std::uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(p[i]);
  return v;
}
std::uint32_t le32(const char* p) {
  std::uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(p[i]);
  return v;
}

}  // namespace

std::uint32_t crc32(std::string_view bytes) {
  static const std::array<std::uint32_t, 256> table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1U) ? 0xEDB88320U ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  std::uint32_t c = 0xFFFFFFFFU;
  for (char ch : bytes) c = table[(c ^ static_cast<unsigned char>(ch)) & 0xFFU] ^ (c >> 8);
  return c ^ 0xFFFFFFFFU;
}

std::uint64_t Section::count() const {
  std::uint64_t n = 1;
  for (std::uint64_t d : dims) n *= d;
  return n;
}

SectionFileWriter::SectionFileWriter(std::string magic, std::uint32_t version)
    : magic_(std::move(magic)), version_(version) {
  if (magic_.empty() || magic_.size() >= kNameBytes) {
    throw std::invalid_argument("SectionFileWriter: magic must have 1..15 characters, got '" +
                                magic_ + "'");
  }
}

void SectionFileWriter::check(const std::string& name, const std::vector<std::uint64_t>& dims,
                              std::size_t count) const {
  if (name.empty() || name.size() >= kNameBytes || name.find('\0') != std::string::npos) {
    throw std::invalid_argument("SectionFileWriter: section name must have 1..15 characters: '" +
                                name + "'");
  }
  for (const Section& s : sections_) {
    if (s.name == name) throw std::invalid_argument("SectionFileWriter: duplicate section " + name);
  }
  if (dims.size() > SectionFile::kMaxRank) {
    throw std::invalid_argument("SectionFileWriter: section " + name + " has rank > 4");
  }
  std::uint64_t n = 1;
  for (std::uint64_t d : dims) n *= d;
  if (n != count) {
    throw std::invalid_argument("SectionFileWriter: section " + name + " dims " + dims_text(dims) +
                                " do not match " + std::to_string(count) + " values");
  }
}

void SectionFileWriter::add_f64(const std::string& name, std::vector<std::uint64_t> dims,
                                std::span<const double> values) {
  check(name, dims, values.size());
  Section s{name, DType::kF64, std::move(dims), {values.begin(), values.end()}, {}, {}};
  sections_.push_back(std::move(s));
}
void SectionFileWriter::add_f32(const std::string& name, std::vector<std::uint64_t> dims,
                                std::span<const float> values) {
  check(name, dims, values.size());
  Section s{name, DType::kF32, std::move(dims), {}, {values.begin(), values.end()}, {}};
  sections_.push_back(std::move(s));
}
void SectionFileWriter::add_i64(const std::string& name, std::vector<std::uint64_t> dims,
                                std::span<const std::int64_t> values) {
  check(name, dims, values.size());
  Section s{name, DType::kI64, std::move(dims), {}, {}, {values.begin(), values.end()}};
  sections_.push_back(std::move(s));
}

std::string SectionFileWriter::bytes() const {
  std::string out;
  put_name(out, magic_);
  put_u32(out, version_);
  put_u32(out, static_cast<std::uint32_t>(sections_.size()));
  for (const Section& s : sections_) {
    put_name(out, s.name);
    put_u32(out, static_cast<std::uint32_t>(s.dtype));
    put_u32(out, static_cast<std::uint32_t>(s.dims.size()));
    for (std::uint64_t d : s.dims) put_u64(out, d);
    std::string payload;
    switch (s.dtype) {
      case DType::kF64:
        for (double v : s.f64) put_u64(payload, std::bit_cast<std::uint64_t>(v));
        break;
      case DType::kF32:
        for (float v : s.f32) put_u32(payload, std::bit_cast<std::uint32_t>(v));
        break;
      case DType::kI64:
        for (std::int64_t v : s.i64) put_u64(payload, static_cast<std::uint64_t>(v));
        break;
    }
    out += payload;
    put_u32(out, crc32(payload));
  }
  out += kEndTag;
  return out;
}

void SectionFileWriter::write(const std::filesystem::path& path) const {
  write_file_atomic(path, bytes());
}

SectionFile SectionFile::parse(std::string_view bytes, const std::string& source,
                               std::string_view expected_magic,
                               std::span<const std::uint32_t> supported_versions) {
  SectionFile file;
  file.source_ = source;
  if (bytes.empty()) throw IoError({source}, "empty file");
  Cursor cur(bytes, source);
  if (bytes.size() < kNameBytes) {
    throw IoError({source}, "truncated: " + std::to_string(bytes.size()) +
                                " bytes, too short for a DVPF file header");
  }
  const std::string_view magic_raw = cur.take(kNameBytes, "the magic");
  std::string padded(expected_magic);
  padded.resize(kNameBytes, '\0');
  if (magic_raw != padded) {
    const std::string found = printable(magic_raw);
    throw IoError({source}, "wrong magic: expected a " + std::string(expected_magic) +
                                " file, found '" + found + "'" +
                                (found.rfind("DVPF-", 0) == 0 ? "" : " (not a DVPF file)"));
  }
  file.version_ = cur.u32("the version");
  bool supported = false;
  std::string list;
  for (std::uint32_t v : supported_versions) {
    supported = supported || v == file.version_;
    list += (list.empty() ? "" : ", ") + std::to_string(v);
  }
  if (!supported) {
    throw IoError({source}, "unsupported " + std::string(expected_magic) + " version " +
                                std::to_string(file.version_) + " (this build reads " + list + ")");
  }
  const std::uint32_t count = cur.u32("the section count");
  if (static_cast<std::uint64_t>(count) * (kNameBytes + 12) > cur.remaining()) {
    throw IoError({source}, "truncated or corrupt: " + std::to_string(count) +
                                " sections cannot fit in the " + std::to_string(cur.remaining()) +
                                " bytes left");
  }
  for (std::uint32_t i = 0; i < count; ++i) {
    Section s;
    const std::string_view name_raw = cur.take(kNameBytes, "section " + std::to_string(i));
    s.name = std::string(name_raw.substr(0, name_raw.find('\0')));
    const std::string what = "section '" + printable(s.name) + "'";
    if (s.name.empty())
      throw IoError({source}, "corrupt: section " + std::to_string(i) + " has no name");
    if (name_raw.find_first_not_of('\0', s.name.size()) != std::string_view::npos) {
      throw IoError({source}, "corrupt: " + what + " name is not NUL-padded");
    }
    if (file.find(s.name) != nullptr) throw IoError({source}, "corrupt: duplicate " + what);
    const std::uint32_t dtype = cur.u32(what + " dtype");
    if (dtype < 1 || dtype > 3) {
      throw IoError({source}, "corrupt: " + what + " has unknown dtype " + std::to_string(dtype));
    }
    s.dtype = static_cast<DType>(dtype);
    const std::uint32_t rank = cur.u32(what + " rank");
    if (rank > kMaxRank) {
      throw IoError({source}, "corrupt: " + what + " has rank " + std::to_string(rank) + " > 4");
    }
    std::uint64_t n = 1;
    for (std::uint32_t r = 0; r < rank; ++r) {
      const std::uint64_t d = cur.u64(what + " dims");
      s.dims.push_back(d);
      if (d != 0 && n > cur.remaining() / d) {
        throw IoError({source}, "truncated or corrupt: " + what + " dims " + dims_text(s.dims) +
                                    " exceed the " + std::to_string(cur.remaining()) +
                                    " bytes left");
      }
      n *= d;
    }
    const std::size_t esize = dtype_size(s.dtype);
    if (n > cur.remaining() / esize) {
      throw IoError({source}, "truncated: " + what + " " + dims_text(s.dims) + " needs " +
                                  std::to_string(n * esize) + " bytes, only " +
                                  std::to_string(cur.remaining()) + " left");
    }
    const std::string_view payload = cur.take(static_cast<std::size_t>(n) * esize, what);
    const std::uint32_t crc = cur.u32(what + " checksum");
    if (crc != crc32(payload)) {
      throw IoError({source}, "corrupt: checksum mismatch in " + what);
    }
    const char* p = payload.data();
    for (std::uint64_t k = 0; k < n; ++k, p += esize) {
      switch (s.dtype) {
        case DType::kF64:
          s.f64.push_back(std::bit_cast<double>(le64(p)));
          break;
        case DType::kF32:
          s.f32.push_back(std::bit_cast<float>(le32(p)));
          break;
        case DType::kI64:
          s.i64.push_back(static_cast<std::int64_t>(le64(p)));
          break;
      }
    }
    file.sections_.push_back(std::move(s));
  }
  if (cur.remaining() < kEndTag.size()) {
    throw IoError({source}, "truncated: missing end tag after the last section");
  }
  if (cur.take(kEndTag.size(), "the end tag") != kEndTag) {
    throw IoError({source},
                  "corrupt: bad end tag at byte " + std::to_string(cur.offset() - kEndTag.size()));
  }
  if (cur.remaining() != 0) {
    throw IoError({source}, "corrupt: " + std::to_string(cur.remaining()) +
                                " unexpected bytes after the end tag");
  }
  return file;
}

SectionFile SectionFile::read(const std::filesystem::path& path, std::string_view expected_magic,
                              std::span<const std::uint32_t> supported_versions) {
  return parse(read_file(path), path.string(), expected_magic, supported_versions);
}

const Section* SectionFile::find(std::string_view name) const {
  for (const Section& s : sections_) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

const Section& SectionFile::require(std::string_view name, DType dtype,
                                    const std::vector<std::uint64_t>& dims) const {
  const Section* s = find(name);
  const std::string what = "section '" + std::string(name) + "'";
  if (s == nullptr) throw IoError({source_}, "missing " + what);
  if (s->dtype != dtype) {
    throw IoError({source_},
                  what + " has dtype " + dtype_name(s->dtype) + ", expected " + dtype_name(dtype));
  }
  if (s->dims != dims) {
    throw IoError({source_},
                  what + " has dims " + dims_text(s->dims) + ", expected " + dims_text(dims));
  }
  for (std::size_t k = 0; k < s->f64.size(); ++k) {
    if (!std::isfinite(s->f64[k])) {
      throw IoError({source_}, what + " holds a non-finite value at index " + std::to_string(k));
    }
  }
  for (std::size_t k = 0; k < s->f32.size(); ++k) {
    if (!std::isfinite(s->f32[k])) {
      throw IoError({source_}, what + " holds a non-finite value at index " + std::to_string(k));
    }
  }
  return *s;
}

}  // namespace dvpf::io
