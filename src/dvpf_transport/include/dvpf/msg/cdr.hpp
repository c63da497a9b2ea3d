// The wire encoding of DVPF messages, vendor neutral: plain CDR (XCDR1, what both vendors send
// for DVPF's @final types) with the 4-byte encapsulation header, for every message of
// fields.hpp. Tools that handle raw samples (dvpf_topic; record / replay) decode and encode
// with it; the cross-vendor tests check it byte for byte against both vendors' generated code
// (Cyclone's idlc serializer and Fast DDS's fastcdr).
//
// Layout: header 00 01 00 00 (CDR little endian; 00 00 = big endian, also decoded; the options
// bytes are ignored: Cyclone pads samples to 4 bytes and says so there), then the fields in IDL
// order, each primitive aligned to its size (at most 8) from the start of the body; bool and
// octet 1 byte; string = uint32 length including the NUL, the characters, NUL; sequence =
// uint32 count then the elements; fixed array = the elements; nested structs inline.
// Header-only (no DDS).
#pragma once

#include <array>
#include <bit>
#include <cstdint>
#include <cstring>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "dvpf/msg/fields.hpp"

namespace dvpf::msg::cdr {

/// Bytes that are not a valid encoding of the message type (the message names the offset).
class DecodeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr std::size_t kHeaderBytes = 4;

class Writer {
 public:
  Writer() { bytes_ = {0x00, 0x01, 0x00, 0x00}; }
  void align(std::size_t n) {
    while ((bytes_.size() - kHeaderBytes) % n != 0) bytes_.push_back(0);
  }
  template <class A>
  void put(A v) {
    static_assert(std::is_arithmetic_v<A>);
    align(sizeof(A));
    const std::size_t at = bytes_.size();
    bytes_.resize(at + sizeof(A));
    std::memcpy(bytes_.data() + at, &v, sizeof(A));  // little endian host (x86-64, arm64)
  }
  void put_raw(const void* p, std::size_t n) {
    const auto* b = static_cast<const std::uint8_t*>(p);
    bytes_.insert(bytes_.end(), b, b + n);
  }
  std::vector<std::uint8_t> take() { return std::move(bytes_); }

 private:
  std::vector<std::uint8_t> bytes_;
};

class Reader {
 public:
  explicit Reader(std::span<const std::uint8_t> bytes) : bytes_(bytes) {
    if (bytes.size() < kHeaderBytes) {
      throw DecodeError("CDR: " + std::to_string(bytes.size()) +
                        " bytes, shorter than the 4-byte encapsulation header");
    }
    if (bytes[0] != 0x00 || bytes[1] > 0x01) {
      throw DecodeError("CDR: encapsulation " + std::to_string(bytes[0]) + "." +
                        std::to_string(bytes[1]) + " is not plain CDR (00 00 or 00 01)");
    }
    swap_ = bytes[1] == 0x00;  // big endian
    pos_ = kHeaderBytes;
  }
  void align(std::size_t n) {
    while ((pos_ - kHeaderBytes) % n != 0) ++pos_;
  }
  void need(std::size_t n) const {
    if (pos_ > bytes_.size() || bytes_.size() - pos_ < n) {
      throw DecodeError("CDR: sample ends at byte " + std::to_string(bytes_.size()) + ", needed " +
                        std::to_string(n) + " more at byte " + std::to_string(pos_));
    }
  }
  template <class A>
  A get() {
    static_assert(std::is_arithmetic_v<A>);
    align(sizeof(A));
    need(sizeof(A));
    A v;
    if (swap_ && sizeof(A) > 1) {
      std::uint8_t tmp[sizeof(A)];
      for (std::size_t i = 0; i < sizeof(A); ++i) tmp[i] = bytes_[pos_ + sizeof(A) - 1 - i];
      std::memcpy(&v, tmp, sizeof(A));
    } else {
      std::memcpy(&v, bytes_.data() + pos_, sizeof(A));
    }
    pos_ += sizeof(A);
    return v;
  }
  const std::uint8_t* raw(std::size_t n) {
    need(n);
    const std::uint8_t* p = bytes_.data() + pos_;
    pos_ += n;
    return p;
  }
  /// A sequence count, checked against the bytes left (each element takes at least
  /// `min_element_bytes`), so a corrupt count cannot make the decoder allocate gigabytes.
  std::uint32_t count(std::size_t min_element_bytes) {
    const auto n = get<std::uint32_t>();
    const std::size_t left = bytes_.size() - pos_;
    if (min_element_bytes > 0 && static_cast<std::size_t>(n) > left / min_element_bytes) {
      throw DecodeError("CDR: sequence of " + std::to_string(n) + " elements at byte " +
                        std::to_string(pos_) + " but only " + std::to_string(left) + " bytes left");
    }
    return n;
  }
  std::size_t position() const { return pos_; }

 private:
  std::span<const std::uint8_t> bytes_;
  std::size_t pos_ = 0;
  bool swap_ = false;
};

// ---- per-type encode / decode (declared first so the structs can nest)
#define DVPF_CDR_DECL(T)                    \
  inline void write(Writer& w, const T& m); \
  inline void read(Reader& r, T& m);        \
  inline constexpr std::size_t min_bytes(const T*) { return 1; }
DVPF_MSG_ALL_TYPES(DVPF_CDR_DECL)
#undef DVPF_CDR_DECL

inline void write(Writer& w, bool v) { w.put<std::uint8_t>(v ? 1 : 0); }
inline void read(Reader& r, bool& v) {
  const auto b = r.get<std::uint8_t>();
  if (b > 1) {
    throw DecodeError("CDR: boolean " + std::to_string(b) + " at byte " +
                      std::to_string(r.position() - 1));
  }
  v = b == 1;
}
template <class A>
requires(std::is_arithmetic_v<A> && !std::is_same_v<A, bool>) inline void write(Writer& w, A v) {
  w.put(v);
}
template <class A>
requires(std::is_arithmetic_v<A> && !std::is_same_v<A, bool>) inline void read(Reader& r, A& v) {
  v = r.get<A>();
}
template <class A>
requires std::is_arithmetic_v<A>
constexpr std::size_t min_bytes(const A*) { return sizeof(A); }

inline void write(Writer& w, const std::string& s) {
  w.put(static_cast<std::uint32_t>(s.size() + 1));
  w.put_raw(s.data(), s.size());
  w.put_raw("", 1);
}
inline void read(Reader& r, std::string& s) {
  const std::uint32_t n = r.count(1);
  if (n == 0) {  // some writers send an empty string as length 0
    s.clear();
    return;
  }
  const std::uint8_t* p = r.raw(n);
  if (p[n - 1] != 0) throw DecodeError("CDR: string not NUL-terminated");
  s.assign(reinterpret_cast<const char*>(p), n - 1);
}
constexpr std::size_t min_bytes(const std::string*) { return 4; }

template <class E>
inline void write(Writer& w, const std::vector<E>& v) {
  w.put(static_cast<std::uint32_t>(v.size()));
  for (const E& e : v) write(w, e);
}
template <class E>
inline void read(Reader& r, std::vector<E>& v) {
  const std::uint32_t n = r.count(min_bytes(static_cast<const E*>(nullptr)));
  v.resize(n);
  for (E& e : v) read(r, e);
}
template <class E, std::size_t N>
inline void write(Writer& w, const std::array<E, N>& a) {
  for (const E& e : a) write(w, e);
}
template <class E, std::size_t N>
inline void read(Reader& r, std::array<E, N>& a) {
  for (E& e : a) read(r, e);
}

#define DVPF_CDR_WRITE_FIELD(f) write(w, m.f);
#define DVPF_CDR_READ_FIELD(f) read(r, m.f);
#define DVPF_CDR_DEF(T)                                                              \
  inline void write(Writer& w, const T& m) { DVPF_FIELDS_##T(DVPF_CDR_WRITE_FIELD) } \
  inline void read(Reader& r, T& m) { DVPF_FIELDS_##T(DVPF_CDR_READ_FIELD) }
DVPF_MSG_ALL_TYPES(DVPF_CDR_DEF)
#undef DVPF_CDR_DEF
#undef DVPF_CDR_WRITE_FIELD
#undef DVPF_CDR_READ_FIELD

/// The serialized sample (encapsulation header + CDR body) of `m`.
template <TopicType T>
std::vector<std::uint8_t> encode(const T& m) {
  Writer w;
  write(w, m);
  return w.take();
}

/// Decodes a serialized sample. Throws DecodeError (trailing padding is allowed).
template <TopicType T>
T decode(std::span<const std::uint8_t> bytes) {
  Reader r(bytes);
  T m;
  read(r, m);
  return m;
}

}  // namespace dvpf::msg::cdr
