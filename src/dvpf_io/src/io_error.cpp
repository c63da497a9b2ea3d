#include "dvpf/io/io_error.hpp"

#include <sstream>

namespace dvpf::io {
namespace {

std::string format(const ErrorLocation& loc, const std::string& message) {
  std::ostringstream out;
  out << (loc.source.empty() ? std::string("<input>") : loc.source);
  if (loc.line > 0) {
    out << ':' << loc.line;
    if (loc.column > 0) out << ':' << loc.column;
  }
  if (!loc.column_name.empty()) out << " (" << loc.column_name << ')';
  out << ": " << message;
  return out.str();
}

}  // namespace

IoError::IoError(ErrorLocation location, const std::string& message)
    : std::runtime_error(format(location, message)),
      location_(std::move(location)),
      message_(message) {}

}  // namespace dvpf::io
