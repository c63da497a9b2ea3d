#include "dvpf/node/node_support.hpp"
#include "dvpf/testing/temp_dir.hpp"

#include <unistd.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

namespace dvpf::node {
namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ParamsError& e) {
    return e.what();
  }
  return "no ParamsError";
}

// Tests that the common keys are read, unknown keys and wrong types are refused with the key
// path named, and the result round-trips through common_to_yaml.
TEST(NodeSupportTest, ReadsCommonParamsWithKeyPathErrors) {
  const YamlReader r("node.yaml");
  const YAML::Node root =
      r.load("node_name: n1\nheartbeat_hz: 5\ndds: {vendor: fastdds, domain_id: 12}\n");
  auto keys = YamlReader::common_keys();
  r.check_keys(root, "", keys);
  CommonParams p = CommonParams::named("default");
  r.get_common(root, &p);
  EXPECT_EQ(p.node_name, "n1");
  EXPECT_EQ(p.heartbeat_hz, 5.0);
  EXPECT_EQ(p.vendor, "fastdds");
  EXPECT_EQ(p.domain_id, 12);
  EXPECT_NO_THROW(p.validate());
  CommonParams back = CommonParams::named("other");
  r.get_common(r.load(common_to_yaml(p)), &back);
  EXPECT_EQ(back.node_name, p.node_name);
  EXPECT_EQ(back.domain_id, p.domain_id);
  EXPECT_EQ(back.vendor, p.vendor);

  EXPECT_NE(error_of([&] { r.check_keys(r.load("nodename: x\n"), "", keys); }).find("nodename"),
            std::string::npos);
  EXPECT_NE(
      error_of([&] { r.get_common(r.load("dds: {domain_id: many}\n"), &p); }).find("dds.domain_id"),
      std::string::npos);
  EXPECT_NE(error_of([&] { r.get_common(r.load("dds: {vendr: x}\n"), &p); }).find("vendr"),
            std::string::npos);
}

// Tests the validation of the common parameters, naming the field.
TEST(NodeSupportTest, ValidatesCommonParams) {
  CommonParams p = CommonParams::named("n");
  p.domain_id = 300;
  EXPECT_NE(error_of([&] { p.validate(); }).find("dds.domain_id = 300"), std::string::npos);
  p = CommonParams::named("n");
  p.vendor = "zeromq";
  EXPECT_NE(error_of([&] { p.validate(); }).find("dds.vendor"), std::string::npos);
  p = CommonParams::named("");
  EXPECT_NE(error_of([&] { p.validate(); }).find("node_name"), std::string::npos);
  p = CommonParams::named("n");
  p.heartbeat_hz = -1.0;
  EXPECT_NE(error_of([&] { p.validate(); }).find("heartbeat_hz"), std::string::npos);
}

// Tests path resolution against the parameter file's folder and the missing-file error.
TEST(NodeSupportTest, ResolvesPathsAndNamesMissingFiles) {
  EXPECT_EQ(resolve_path("", "/etc/dvpf"), std::filesystem::path());
  EXPECT_EQ(resolve_path("/abs/m.dvpf", "/etc/dvpf"), std::filesystem::path("/abs/m.dvpf"));
  EXPECT_EQ(resolve_path("m.dvpf", "/etc/dvpf"), std::filesystem::path("/etc/dvpf/m.dvpf"));
  EXPECT_NE(error_of([] {
              (void)read_text_file("/no/such/params.yaml");
            }).find("/no/such/params.yaml: cannot open the file"),
            std::string::npos);
  EXPECT_EQ(read_text_file_or_empty(""), "");
}

// Tests that a parameter file above 16 MiB is refused before it is read, naming file and limit.
TEST(NodeSupportTest, RefusesParameterFilesAboveTheSizeLimit) {
  const dvpf::testing::TempDir tmp("dvpf_node_big_params");
  const std::filesystem::path f = tmp / "big.yaml";
  { std::ofstream(f) << "node_name: n\n"; }
  std::filesystem::resize_file(f, (std::uint64_t{16} << 20) + 1);  // sparse: no disk used
  const std::string e = error_of([&] { (void)read_text_file(f); });
  EXPECT_NE(e.find(f.string() + ": is 16777217 bytes, above the limit of 16777216 bytes"),
            std::string::npos)
      << e;
  std::filesystem::resize_file(f, 12);
  EXPECT_EQ(read_text_file(f), "node_name: n");
}

}  // namespace
}  // namespace dvpf::node
