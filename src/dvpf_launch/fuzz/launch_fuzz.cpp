// libFuzzer target: the launch-file parser. Any input either parses or throws
// launch::LaunchError naming the file; nothing else escapes, no memory error. Parsing never
// starts anything (the launcher does), and paths stay paths.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "dvpf/launch/launch_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const dvpf::launch::LaunchFile f =
        dvpf::launch::parse_launch_file(text, "fuzz/launch.yaml", "fuzz");
    (void)f.nodes.size();
  } catch (const dvpf::launch::LaunchError&) {
  }
  return 0;
}
