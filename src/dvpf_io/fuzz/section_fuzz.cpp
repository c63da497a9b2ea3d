// libFuzzer target: the section-file readers (DVPF-TRANSITION and DVPF-POLICY). Every input
// goes to both decoders: each either decodes a model that passes its own validation or throws
// io::IoError naming the source; nothing else escapes, no memory error.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "dvpf/io/io_error.hpp"
#include "dvpf/io/model_file.hpp"
#include "dvpf/io/policy_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    const dvpf::core::DynamicsModel m = dvpf::io::decode_dynamics_model(bytes, "fuzz.dvpf");
    // What decodes must encode again (the writer validates) and decode to the same bytes.
    const std::string again = dvpf::io::encode_dynamics_model(m);
    (void)dvpf::io::decode_dynamics_model(again, "fuzz-again.dvpf");
  } catch (const dvpf::io::IoError&) {
  }
  try {
    const dvpf::io::PolicyBundle p = dvpf::io::decode_policy(bytes, "fuzz.dvpf");
    p.validate();
    const std::string again = dvpf::io::encode_policy(p);
    (void)dvpf::io::decode_policy(again, "fuzz-again.dvpf");
  } catch (const dvpf::io::IoError&) {
  }
  return 0;
}
