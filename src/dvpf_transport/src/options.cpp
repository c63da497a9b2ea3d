#include "dvpf/transport/options.hpp"

#include <charconv>
#include <cstdlib>
#include <optional>
#include <stdexcept>
#include <string>

namespace dvpf::transport {
namespace {

int parse_domain(std::string_view s) {
  int v = -1;
  const auto* end = s.data() + s.size();
  auto [ptr, ec] = std::from_chars(s.data(), end, v);
  if (ec != std::errc() || ptr != end || v < 0 || v > 232) {
    throw std::invalid_argument("domain id '" + std::string(s) + "' is not an integer in [0, 232]");
  }
  return v;
}

}  // namespace

const char* to_string(Vendor v) {
  switch (v) {
    case Vendor::kCycloneDds:
      return "cyclonedds";
    case Vendor::kFastDds:
      return "fastdds";
    case Vendor::kInProcess:
      return "inprocess";
  }
  return "unknown";
}

Vendor parse_vendor(std::string_view name) {
  if (name == "cyclonedds" || name == "cyclone") return Vendor::kCycloneDds;
  if (name == "fastdds" || name == "fastrtps") return Vendor::kFastDds;
  if (name == "inprocess") return Vendor::kInProcess;
  throw std::invalid_argument("unknown DDS vendor '" + std::string(name) +
                              "' (expected cyclonedds, fastdds or inprocess)");
}

ParticipantOptions participant_options_from(int argc, const char* const* argv,
                                            ParticipantOptions defaults) {
  ParticipantOptions o = std::move(defaults);
  if (const char* e = std::getenv("DVPF_DDS"); e != nullptr && *e != '\0')
    o.vendor = parse_vendor(e);
  if (const char* e = std::getenv("DVPF_DOMAIN_ID"); e != nullptr && *e != '\0') {
    o.domain_id = parse_domain(e);
  }
  for (int i = 1; i < argc; ++i) {
    const std::string_view a(argv[i]);
    auto value = [&](std::string_view flag) -> std::optional<std::string_view> {
      if (a == flag) {
        if (i + 1 >= argc) throw std::invalid_argument(std::string(flag) + " needs a value");
        return std::string_view(argv[++i]);
      }
      if (a.size() > flag.size() && a.substr(0, flag.size()) == flag && a[flag.size()] == '=') {
        return a.substr(flag.size() + 1);
      }
      return std::nullopt;
    };
    if (auto v = value("--dds")) {
      o.vendor = parse_vendor(*v);
    } else if (auto d = value("--domain-id")) {
      o.domain_id = parse_domain(*d);
    }
  }
  return o;
}

}  // namespace dvpf::transport
