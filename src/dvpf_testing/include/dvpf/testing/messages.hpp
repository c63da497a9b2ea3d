// Message generators for tests (dvpf_testing; names dvpf_transport types: the consumer links
// dvpf_transport): fill every field of a message with seeded pseudo-random values, and name the
// first field where two messages differ. Header-only; used by the converter and cross-vendor
// tests (also by node tests that need arbitrary messages).
#pragma once

#include <array>
#include <cstdint>
#include <random>
#include <string>
#include <type_traits>
#include <vector>

#include "dvpf/msg/fields.hpp"

namespace dvpf::msg::testing {

/// Random source; `sequence_length` is the length given to every sequence field.
struct Gen {
  std::mt19937_64 rng;
  std::size_t sequence_length = 7;
  explicit Gen(std::uint64_t seed, std::size_t seq_len = 7) : rng(seed), sequence_length(seq_len) {}
};

#define DVPF_TESTING_DECL(T)      \
  inline void fill(T& m, Gen& g); \
  inline std::string first_difference(const T& a, const T& b, const std::string& path);
DVPF_MSG_ALL_TYPES(DVPF_TESTING_DECL)
#undef DVPF_TESTING_DECL

inline void fill(bool& v, Gen& g) { v = (g.rng() & 1U) != 0; }
template <class A>
requires std::is_arithmetic_v<A>
inline void fill(A& v, Gen& g) {
  if constexpr (std::is_floating_point_v<A>) {
    v = static_cast<A>(std::uniform_real_distribution<double>(-1000.0, 1000.0)(g.rng));
  } else {
    v = static_cast<A>(g.rng());
  }
}
inline void fill(std::string& v, Gen& g) {
  const std::size_t n = 1 + g.rng() % 24;
  v.resize(n);
  for (char& c : v) c = static_cast<char>('a' + g.rng() % 26);
}
template <class E>
inline void fill(std::vector<E>& v, Gen& g) {
  v.resize(g.sequence_length);
  for (auto& e : v) fill(e, g);
}
template <class E, std::size_t N>
inline void fill(std::array<E, N>& v, Gen& g) {
  for (auto& e : v) fill(e, g);
}

template <class A>
inline std::string first_difference(const A& a, const A& b, const std::string& path) {
  if constexpr (requires {
                  a.size();
                  a[0];
                } &&
                !std::is_same_v<A, std::string>) {
    if (a.size() != b.size()) {
      return path + ".size() " + std::to_string(a.size()) + " vs " + std::to_string(b.size());
    }
    for (std::size_t i = 0; i < a.size(); ++i) {
      std::string d = first_difference(a[i], b[i], path + "[" + std::to_string(i) + "]");
      if (!d.empty()) return d;
    }
    return {};
  } else {
    return a == b ? std::string() : path;
  }
}

#define DVPF_TESTING_FILL_FIELD(f) fill(m.f, g);
#define DVPF_TESTING_DIFF_FIELD(f) \
  if (std::string d = first_difference(a.f, b.f, path + "." #f); !d.empty()) return d;
#define DVPF_TESTING_DEF(T)                                                              \
  inline void fill(T& m, Gen& g) { DVPF_FIELDS_##T(DVPF_TESTING_FILL_FIELD) }            \
  inline std::string first_difference(const T& a, const T& b, const std::string& path) { \
    DVPF_FIELDS_##T(DVPF_TESTING_DIFF_FIELD) return {};                                  \
  }
DVPF_MSG_ALL_TYPES(DVPF_TESTING_DEF)
#undef DVPF_TESTING_DEF
#undef DVPF_TESTING_FILL_FIELD
#undef DVPF_TESTING_DIFF_FIELD

/// A message of type T with every field set from `seed`.
template <class T>
T random_message(std::uint64_t seed, std::size_t sequence_length = 7) {
  Gen g(seed, sequence_length);
  T m;
  fill(m, g);
  return m;
}

/// Empty when a == b, else the path of the first differing field, e.g. "Odometry.covariance[3]".
template <TopicType T>
std::string first_difference(const T& a, const T& b) {
  std::string name = MsgTraits<T>::name;
  return first_difference(a, b, name.substr(name.rfind(':') + 1));
}

}  // namespace dvpf::msg::testing
