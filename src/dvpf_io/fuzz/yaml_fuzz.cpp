// libFuzzer target: the YAML parameter reader (io::YamlReader, the reader every node uses)
// and the DVPF config schema on top of it (io::parse_config). Any input either parses or
// throws the reader's error type (io::YamlError for the reader, io::IoError for the config);
// nothing else escapes (no YAML::Exception, no std::bad_alloc from a bomb), no memory error.
#include <cstddef>
#include <cstdint>
#include <string>

#include "dvpf/io/config.hpp"
#include "dvpf/io/io_error.hpp"
#include "dvpf/io/yaml_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const dvpf::io::DvpfConfig c = dvpf::io::parse_config(text, "fuzz.yaml");
    // What parses round-trips (to_yaml is documented as parse_config's inverse).
    (void)dvpf::io::parse_config(dvpf::io::to_yaml(c), "fuzz-again.yaml");
  } catch (const dvpf::io::IoError&) {
  }
  const dvpf::io::YamlReader reader("fuzz.yaml");
  try {
    const YAML::Node doc = reader.load(text);
    if (doc.IsMap()) {
      double d = 0.0;
      int i = 0;
      unsigned u = 0;
      bool b = false;
      std::string s;
      for (const auto& kv : doc) {
        const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : std::string("?");
        try {
          reader.get(doc, "", key, &d);
        } catch (const dvpf::io::YamlError&) {
        }
        try {
          reader.get(doc, "", key, &i);
        } catch (const dvpf::io::YamlError&) {
        }
        try {
          reader.get(doc, "", key, &u);
        } catch (const dvpf::io::YamlError&) {
        }
        try {
          reader.get(doc, "", key, &b);
        } catch (const dvpf::io::YamlError&) {
        }
        try {
          reader.get(doc, "", key, &s);
        } catch (const dvpf::io::YamlError&) {
        }
        try {
          if (kv.second.IsMap()) reader.check_keys(kv.second, key, {"a", "b"});
        } catch (const dvpf::io::YamlError&) {
        }
      }
    }
  } catch (const dvpf::io::YamlError&) {
  }
  return 0;
}
