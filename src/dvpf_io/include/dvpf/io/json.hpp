// JSON for DVPF's metrics files: nlohmann::ordered_json (keys stay in the order they were
// set) and the one way DVPF writes it.
//
//   io::Json j;
//   j["samples"] = 42;
//   j["table1"]["+x"] = 0.5;
//   out << io::json_text(j);
//
// json_text: pretty-printed with a 2-space indent and a newline at the end; NaN and +-Inf
// become null; a double with an integral value is written as an integer ("1", not "1.0",
// as the metrics files always had it); other doubles in the shortest form that reads back
// exactly; bytes that are not UTF-8 are replaced (never a throw on a file name).
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace dvpf::io {

using Json = nlohmann::ordered_json;

/// The text of `j` as DVPF writes it (see above).
std::string json_text(Json j);

}  // namespace dvpf::io
