// Run-time choice of the DDS vendor and domain: `--dds cyclonedds|fastdds|inprocess`,
// `--domain-id N`, or the environment variables DVPF_DDS and DVPF_DOMAIN_ID.
// Command-line options win over the environment; the default is Cyclone DDS on domain 0.
#pragma once

#include <string>
#include <string_view>

namespace dvpf::transport {

enum class Vendor { kCycloneDds, kFastDds, kInProcess };

/// "cyclonedds", "fastdds" or "inprocess".
const char* to_string(Vendor v);

/// Parses "cyclonedds" (also "cyclone"), "fastdds" (also "fastrtps"), "inprocess".
/// Throws std::invalid_argument naming the value otherwise.
Vendor parse_vendor(std::string_view name);

struct ParticipantOptions {
  Vendor vendor = Vendor::kCycloneDds;
  int domain_id = 0;          ///< 0..232 (DDS limit for UDP port mapping)
  std::string name = "dvpf";  ///< participant name, shown in discovery tools
};

/// Reads DVPF_DDS / DVPF_DOMAIN_ID, then `--dds X`, `--dds=X`, `--domain-id N`,
/// `--domain-id=N` from argv (other arguments are ignored and left alone).
/// Throws std::invalid_argument for an unknown vendor or a bad domain id.
ParticipantOptions participant_options_from(int argc, const char* const* argv,
                                            ParticipantOptions defaults = {});

}  // namespace dvpf::transport
