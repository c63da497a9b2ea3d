#include "dvpf/io/json.hpp"

#include <cmath>
#include <cstdint>

namespace dvpf::io {
namespace {

// Integral doubles as integers, exactly representable ones only (|v| < 2^53).
void integral_as_integer(Json& j) {
  if (j.is_structured()) {
    for (Json& e : j) integral_as_integer(e);
    return;
  }
  if (!j.is_number_float()) return;
  const double v = j.get<double>();
  if (std::isfinite(v) && std::trunc(v) == v && std::fabs(v) < 9007199254740992.0) {
    j = static_cast<std::int64_t>(v);
  }
}

}  // namespace

std::string json_text(Json j) {
  integral_as_integer(j);
  return j.dump(2, ' ', false, Json::error_handler_t::replace) + '\n';
}

}  // namespace dvpf::io
