// Conversions between dvpf::msg structs and the idlc-generated C types (private).
//
// to_c() builds a C sample that BORROWS the buffers of the neutral message (strings, numeric
// sequences): it is valid while both the message and the Arena live, and is only meant to be
// passed to dds_write() (which serialises at once). from_c() deep-copies a C sample.
#pragma once

#include <cstddef>
#include <cstring>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include <dvpf_idl/cyclone/Common.h>
#include <dvpf_idl/cyclone/Learner.h>
#include <dvpf_idl/cyclone/Perception.h>
#include <dvpf_idl/cyclone/Planning.h>
#include <dvpf_idl/cyclone/Vehicle.h>

#include "dvpf/msg/fields.hpp"
#include "dvpf/msg/messages.hpp"

namespace dvpf::transport::cyclone {

/// Owns the temporary arrays of C samples made by to_c().
class Arena {
 public:
  template <class T>
  T* alloc(std::size_t n) {
    static_assert(std::is_trivially_copyable_v<T>);
    blocks_.push_back(std::make_unique<std::max_align_t[]>(
        (n * sizeof(T) + sizeof(std::max_align_t) - 1) / sizeof(std::max_align_t) + 1));
    return reinterpret_cast<T*>(blocks_.back().get());
  }

 private:
  std::vector<std::unique_ptr<std::max_align_t[]>> blocks_;
};

/// The generated C type of a neutral message type.
template <class T>
struct CType;
#define DVPF_CY_CTYPE(T)                                                                \
  template <>                                                                           \
  struct CType<msg::T> {                                                                \
    using type = dvpf_msgs_##T;                                                         \
    static const dds_topic_descriptor_t* descriptor() { return &dvpf_msgs_##T##_desc; } \
  };
DVPF_MSG_ALL_TYPES(DVPF_CY_CTYPE)
#undef DVPF_CY_CTYPE

// Struct overloads first, so the templates below find them.
#define DVPF_CY_DECL(T)                                   \
  void to_c(const msg::T& s, dvpf_msgs_##T& d, Arena& a); \
  void from_c(const dvpf_msgs_##T& s, msg::T& d);
DVPF_MSG_ALL_TYPES(DVPF_CY_DECL)
#undef DVPF_CY_DECL

template <class A, class B>
requires std::is_arithmetic_v<A> && std::is_arithmetic_v<B>
inline void to_c(const A& s, B& d, Arena&) {
  static_assert(sizeof(A) == sizeof(B), "neutral and C field sizes differ");
  d = static_cast<B>(s);
}
template <class A, class B>
requires std::is_arithmetic_v<A> && std::is_arithmetic_v<B>
inline void from_c(const B& s, A& d) {
  static_assert(sizeof(A) == sizeof(B), "neutral and C field sizes differ");
  d = static_cast<A>(s);
}

inline void to_c(const std::string& s, char*& d, Arena&) { d = const_cast<char*>(s.c_str()); }
inline void from_c(const char* s, std::string& d) { d = (s != nullptr) ? s : ""; }

template <class Seq>
concept CSequence = requires(Seq q) {
  q._buffer;
  q._length;
  q._maximum;
  q._release;
};

template <class E, CSequence Seq>
inline void to_c(const std::vector<E>& s, Seq& d, Arena& a) {
  using CE = std::remove_pointer_t<decltype(d._buffer)>;
  d._length = static_cast<std::uint32_t>(s.size());
  d._maximum = d._length;
  d._release = false;
  if constexpr (std::is_same_v<E, CE> && std::is_arithmetic_v<E>) {
    d._buffer = const_cast<E*>(s.data());
  } else {
    d._buffer = a.alloc<CE>(s.size());
    for (std::size_t i = 0; i < s.size(); ++i) to_c(s[i], d._buffer[i], a);
  }
}
template <class E, CSequence Seq>
inline void from_c(const Seq& s, std::vector<E>& d) {
  using CE = std::remove_pointer_t<decltype(s._buffer)>;
  if constexpr (std::is_same_v<E, CE> && std::is_arithmetic_v<E>) {
    d.assign(s._buffer, s._buffer + s._length);
  } else {
    d.resize(s._length);
    for (std::size_t i = 0; i < s._length; ++i) from_c(s._buffer[i], d[i]);
  }
}

template <class E, std::size_t N, class CE>
inline void to_c(const std::array<E, N>& s, CE (&d)[N], Arena& a) {
  for (std::size_t i = 0; i < N; ++i) to_c(s[i], d[i], a);
}
template <class E, std::size_t N, class CE>
inline void from_c(const CE (&s)[N], std::array<E, N>& d) {
  for (std::size_t i = 0; i < N; ++i) from_c(s[i], d[i]);
}

}  // namespace dvpf::transport::cyclone
