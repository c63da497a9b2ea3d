// The one error type of the dvpf_io boundary: a file (or stream) that cannot be read, written
// or understood.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <utility>

namespace dvpf::io {

/// Where in an input the problem lies. `line` and `column` are 1-based; 0 means unknown.
/// `column_name` names a CSV column or a YAML key path when known.
struct ErrorLocation {
  ErrorLocation(std::string source_name = {}, std::size_t line_no = 0, std::size_t column_no = 0,
                std::string column_label = {})
      : source(std::move(source_name)),
        line(line_no),
        column(column_no),
        column_name(std::move(column_label)) {}

  std::string source;  ///< file path or stream name
  std::size_t line = 0;
  std::size_t column = 0;
  std::string column_name;
};

/// Thrown by every dvpf_io reader and writer. what() is
/// "<source>:<line>:<column> (<column_name>): <message>", omitting the parts that are unknown,
/// so a user can jump straight to the offending spot.
class IoError : public std::runtime_error {
 public:
  IoError(ErrorLocation location, const std::string& message);

  const ErrorLocation& location() const { return location_; }
  /// The message without the location prefix.
  const std::string& message() const { return message_; }

 private:
  ErrorLocation location_;
  std::string message_;
};

}  // namespace dvpf::io
