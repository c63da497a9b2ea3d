// The IDL files of dvpf_idl, embedded at build time (cmake/embed_idl.cmake).
#pragma once

#include <string_view>
#include <vector>

namespace dvpf::bag::detail {

struct IdlSource {
  std::string_view file;  ///< e.g. "Vehicle.idl"
  std::string_view text;
};

const std::vector<IdlSource>& idl_sources();

}  // namespace dvpf::bag::detail
