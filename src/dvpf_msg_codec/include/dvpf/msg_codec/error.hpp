// The one error type of the message <-> core boundary.
#pragma once

#include <stdexcept>

namespace dvpf::msg_codec {

/// A message that cannot become a core value, or core values that cannot become a message (the
/// text names the field, the value and the rule).
class ConversionError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

}  // namespace dvpf::msg_codec
