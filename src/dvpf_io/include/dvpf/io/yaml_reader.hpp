// The YAML parameter reader shared by the DVPF node packages (dvpf_launch, dvpf_vehicle_link,
// dvpf_estimator, dvpf_planner): typed values from a YAML mapping, unknown keys and wrong types
// rejected with the key path named, e.g.
//   "planner.yaml: expert.radius_m: expected a number, got 'big'"
//   "launch.yaml: nodes[0].colour: unknown key (known: args, env, name)"
// Every error is "<source>: <path>: <problem>" and is thrown as the caller's own exception type
// (see throw_as), so each package keeps its LaunchError / ParamsError.
//
// It is the one YAML reading base of DVPF: the DvpfConfig parser (io/src/config.cpp) and
// dvpf_sim's world / parameter files read through it too, keeping their own message layout
// with a RaiseIssue ("<file>:<line>:<col> (<key>): <problem>" as io::IoError, and
// "<file>: field '<path>': <problem>").
//
// The header uses yaml-cpp: a target that includes it links yaml-cpp itself (dvpf_io links it
// privately).
#pragma once

#include <cmath>
#include <cstdint>
#include <set>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

#include <yaml-cpp/yaml.h>

namespace dvpf::io {

/// What a YamlReader throws when the caller names no exception type.
class YamlError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// An error factory for YamlReader: throws `Error(message)`.
template <class Error>
[[noreturn]] void throw_as(const std::string& message) {
  throw Error(message);
}

/// How a type error words a node that is not a scalar (a sequence, a mapping or null).
enum class NonScalarText {
  kOmit,        ///< "expected a number"
  kNotAScalar,  ///< "expected a number, got '<not a scalar>'"
  kKind,        ///< "expected a number, got '<sequence>'" (anything else: '<mapping>')
};

/// One problem found by a YamlReader: where (line and column 1-based, 0 when unknown) and what.
struct YamlIssue {
  const std::string& source;
  const std::string& path;
  const std::string& problem;
  std::size_t line = 0;
  std::size_t column = 0;
};

class YamlReader {
 public:
  /// Throws an exception with what() == message. Must not return.
  using Raise = void (*)(const std::string& message);
  /// Throws the caller's exception for an issue, in the caller's message layout. Must not
  /// return.
  using RaiseIssue = void (*)(const YamlIssue& issue);

  /// `source` prefixes every message (usually the file name). `raise` throws the caller's
  /// exception type, e.g. `io::throw_as<ParamsError>`.
  explicit YamlReader(std::string source, Raise raise = &throw_as<YamlError>,
                      NonScalarText non_scalar = NonScalarText::kOmit)
      : source_(std::move(source)), raise_(raise), non_scalar_(non_scalar) {}
  /// Every problem goes to `raise_issue` (the message layout is the caller's).
  YamlReader(std::string source, RaiseIssue raise_issue,
             NonScalarText non_scalar = NonScalarText::kOmit)
      : source_(std::move(source)), raise_issue_(raise_issue), non_scalar_(non_scalar) {}

  const std::string& source() const { return source_; }

  /// Parses text; an empty document gives a null node. A syntax error raises
  /// "<source>: YAML syntax error: <yaml-cpp's message>".
  YAML::Node load(const std::string& text) const;

  /// Raises "<source>: <path>: <problem>".
  [[noreturn]] void fail(const std::string& path, const std::string& problem) const;
  /// fail() with the line and column of `node` (a RaiseIssue sees them; the default message
  /// layout has no place for them).
  [[noreturn]] void fail_at(const YAML::Node& node, const std::string& path,
                            const std::string& problem) const;

  /// Raises "<path>: expected a mapping" ("<document>" for the empty path) unless `map` is a
  /// mapping, and "<path>.<key>: unknown key (known: a, b, c)" for a key not in `allowed`.
  void check_keys(const YAML::Node& map, const std::string& path,
                  const std::set<std::string>& allowed) const;

  /// "path.key", or "key" for the empty path.
  static std::string join(const std::string& path, const std::string& key);

  /// The scalar `n` (at `path`) as T; a type error raises "expected <what>, got '<text>'"
  /// (a non-scalar worded as the reader's NonScalarText says).
  template <class T>
  T value(const YAML::Node& n, const std::string& path, const std::string& what) const {
    if (!n.IsScalar()) fail_at(n, path, "expected " + what + non_scalar_suffix(n));
    try {
      return n.as<T>();
    } catch (const YAML::Exception&) {
      fail_at(n, path, "expected " + what + ", got '" + n.Scalar() + "'");
    }
  }

  /// map[key] into *out when the key is present (*out is left alone otherwise); returns whether
  /// it was. `what` names the type in messages (default: type_name<T>()). Floating-point values
  /// must also be finite ("<path>.<key>: must be finite").
  template <class T>
  bool get(const YAML::Node& map, const std::string& path, const std::string& key, T* out,
           const char* what = nullptr) const {
    const YAML::Node n = map[key];
    if (!n) return false;
    *out = value<T>(n, join(path, key), what != nullptr ? std::string(what) : type_name<T>());
    if constexpr (std::is_floating_point_v<T>) {
      if (!std::isfinite(*out)) fail_at(n, join(path, key), "must be finite");
    }
    return true;
  }

  /// "true or false", "a number", "an integer", "a non-negative integer" or "a string".
  template <class T>
  static std::string type_name() {
    if constexpr (std::is_same_v<T, bool>)
      return "true or false";
    else if constexpr (std::is_floating_point_v<T>)
      return "a number";
    else if constexpr (std::is_integral_v<T> && std::is_unsigned_v<T>)
      return "a non-negative integer";
    else if constexpr (std::is_integral_v<T>)
      return "an integer";
    else
      return "a string";
  }

 private:
  /// "", ", got '<not a scalar>'" or ", got '<sequence>'" / ", got '<mapping>'".
  std::string non_scalar_suffix(const YAML::Node& n) const;

  [[noreturn]] void report(const YamlIssue& issue) const;

  std::string source_;
  Raise raise_ = &throw_as<YamlError>;
  RaiseIssue raise_issue_ = nullptr;
  NonScalarText non_scalar_;
};

}  // namespace dvpf::io
