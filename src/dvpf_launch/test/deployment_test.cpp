// Tests of deployment files and the DDS configuration generated from them.
#include "dvpf/launch/deployment.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dvpf/launch/launch_file.hpp"
#include "dvpf/testing/temp_dir.hpp"

namespace dvpf::launch {
namespace {

namespace fs = std::filesystem;

constexpr const char* kTwoHosts = R"(
name: lab
participants_per_host: 20
hosts:
  - {name: drone, address: 198.18.0.1, role: drone}
  - {name: ground, address: 198.18.0.2, role: ground_station}
)";

std::string error_of(const std::string& yaml) {
  try {
    parse_deployment(yaml, "deploy.yaml");
  } catch (const LaunchError& e) {
    return e.what();
  }
  return "";
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

// Tests that every key is read, with multicast off by default.
TEST(DeploymentTest, ReadsHostsAndDefaults) {
  const Deployment d = parse_deployment(kTwoHosts, "deploy.yaml");
  EXPECT_EQ(d.name, "lab");
  EXPECT_FALSE(d.multicast);
  EXPECT_EQ(d.participants_per_host, 20);
  ASSERT_EQ(d.hosts.size(), 2U);
  EXPECT_EQ(d.host("ground").address, "198.18.0.2");
  EXPECT_EQ(d.host("drone").role, "drone");
  const Deployment one = parse_deployment("hosts: [{name: a, address: 10.0.0.1}]", "x.yaml");
  EXPECT_EQ(one.participants_per_host, 32);
  EXPECT_TRUE(one.hosts[0].role.empty());
}

// Tests that mistakes are errors naming the file, the key path and the value.
TEST(DeploymentTest, MistakesNameTheKeyAndTheValue) {
  EXPECT_NE(error_of("hosts: []").find("deploy.yaml: hosts: expected a non-empty list"),
            std::string::npos);
  EXPECT_NE(error_of("hosts: [{name: a, address: 10.0.0.300}]").find("hosts[0].address"),
            std::string::npos);
  EXPECT_NE(error_of("hosts: [{name: a, address: 10.0.0.300}]").find("not an IPv4 address"),
            std::string::npos);
  EXPECT_NE(error_of("hosts: [{name: a, address: 10.0.0.1}, {name: a, address: 10.0.0.2}]")
                .find("hosts[1].name: 'a' appears twice"),
            std::string::npos);
  EXPECT_NE(error_of("hosts: [{name: a, address: 10.0.0.1}, {name: b, address: 10.0.0.1}]")
                .find("used by two hosts"),
            std::string::npos);
  EXPECT_NE(error_of("hosts: [{name: a, address: 10.0.0.1, role: pilot}]").find("hosts[0].role"),
            std::string::npos);
  EXPECT_NE(error_of("hosts: [{name: a, address: 10.0.0.1}]\nmulticast: maybe").find("multicast"),
            std::string::npos);
  EXPECT_NE(error_of("hosts: [{name: a, address: 10.0.0.1}]\nparticipants_per_host: 0")
                .find("participants_per_host: must be in [1, 100]"),
            std::string::npos);
  EXPECT_NE(error_of("hosts: [{name: a, address: 10.0.0.1}]\npeers: []").find("peers"),
            std::string::npos);
  const Deployment d = parse_deployment(kTwoHosts, "deploy.yaml");
  try {
    d.host("tower");
    ADD_FAILURE() << "an unknown host was accepted";
  } catch (const LaunchError& e) {
    EXPECT_NE(
        std::string(e.what()).find("no host 'tower' in the deployment (hosts: drone, ground)"),
        std::string::npos)
        << e.what();
  }
}

// Tests the Cyclone configuration: the host's own address as its one interface, every host
// as a unicast peer, no multicast, automatic participant indices over the configured range.
TEST(DeploymentTest, CycloneConfigIsUnicastToEveryHost) {
  const Deployment d = parse_deployment(kTwoHosts, "deploy.yaml");
  const std::string x = cyclonedds_config(d, "drone");
  EXPECT_NE(x.find("<NetworkInterface address=\"198.18.0.1\"/>"), std::string::npos) << x;
  EXPECT_NE(x.find("<AllowMulticast>false</AllowMulticast>"), std::string::npos) << x;
  EXPECT_NE(x.find("<Peer address=\"198.18.0.1\"/><Peer address=\"198.18.0.2\"/>"),
            std::string::npos)
      << x;
  EXPECT_NE(x.find("<ParticipantIndex>auto</ParticipantIndex>"), std::string::npos) << x;
  EXPECT_NE(x.find("<MaxAutoParticipantIndex>19</MaxAutoParticipantIndex>"), std::string::npos);
  // The other host's file differs only in its own interface.
  const std::string g = cyclonedds_config(d, "ground");
  EXPECT_NE(g.find("<NetworkInterface address=\"198.18.0.2\"/>"), std::string::npos) << g;
  EXPECT_EQ(std::regex_replace(g, std::regex("198\\.18\\.0\\.2\"/></Interfaces>"), ""),
            std::regex_replace(x, std::regex("198\\.18\\.0\\.1\"/></Interfaces>"), ""));
}

// Tests the Fast DDS profile: the default participant profile, every host as an initial peer,
// metatraffic and user traffic on the host's address, no multicast locator.
TEST(DeploymentTest, FastDdsProfileIsUnicastToEveryHost) {
  const Deployment d = parse_deployment(kTwoHosts, "deploy.yaml");
  const std::string x = fastdds_profile(d, "ground");
  EXPECT_NE(x.find("is_default_profile=\"true\""), std::string::npos) << x;
  EXPECT_EQ(count(x, "<initialPeersList>"), 1U);
  const std::size_t peers = x.find("<initialPeersList>");
  const std::size_t peers_end = x.find("</initialPeersList>");
  const std::string peer_list = x.substr(peers, peers_end - peers);
  EXPECT_EQ(count(peer_list, "<address>"), 2U) << peer_list;
  EXPECT_NE(peer_list.find("198.18.0.1"), std::string::npos);
  EXPECT_NE(x.find("<metatrafficUnicastLocatorList><locator><udpv4><address>198.18.0.2"),
            std::string::npos)
      << x;
  EXPECT_NE(x.find("<defaultUnicastLocatorList><locator><udpv4><address>198.18.0.2"),
            std::string::npos)
      << x;
  EXPECT_EQ(x.find("Multicast"), std::string::npos) << x;
  // Balanced elements (a cheap well-formedness check; the two-host test runs it for real).
  for (const char* tag : {"dds", "profiles", "participant", "rtps", "builtin", "locator"}) {
    EXPECT_EQ(count(x, std::string("<") + tag + ">") + count(x, std::string("<") + tag + " "),
              count(x, std::string("</") + tag + ">"))
        << tag;
  }
  Deployment m = d;
  m.multicast = true;
  EXPECT_NE(fastdds_profile(m, "ground").find("<metatrafficMulticastLocatorList>"),
            std::string::npos);
  EXPECT_NE(cyclonedds_config(m, "ground").find("<AllowMulticast>true"), std::string::npos);
}

// Tests that the written files are what the functions return and that the environment points
// every DVPF node and tool at them.
TEST(DeploymentTest, WritesTheFilesAndTheEnvironment) {
  const Deployment d = parse_deployment(kTwoHosts, "deploy.yaml");
  const dvpf::testing::TempDir tmp("dvpf_deploy_test");
  const fs::path& dir = tmp.path();
  const auto env = write_dds_config(d, "drone", dir / "nested");
  auto read = [](const fs::path& p) {
    std::ifstream in(p);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  };
  ASSERT_EQ(env.size(), 3U);
  EXPECT_EQ(env.at("CYCLONEDDS_URI"), "file://" + (dir / "nested" / "cyclonedds.xml").string());
  EXPECT_EQ(read(dir / "nested" / "cyclonedds.xml"), cyclonedds_config(d, "drone") + "\n");
  EXPECT_EQ(read(env.at("FASTRTPS_DEFAULT_PROFILES_FILE")), fastdds_profile(d, "drone") + "\n");
  EXPECT_EQ(env.at("DVPF_FASTDDS_PEERS_RANGE"), "20");
}

// Tests the deployment's geofence: read, handed to the nodes as DVPF_GEOFENCE (min then max,
// the vehicle link's form), absent means no variable, and mistakes name the key.
TEST(DeploymentTest, GeofenceReachesTheNodesEnvironment) {
  EXPECT_TRUE(deployment_environment(parse_deployment(kTwoHosts, "d.yaml")).empty());
  const Deployment d = parse_deployment(
      std::string(kTwoHosts) + "geofence: {min_m: [-3, -2.5, 0], max_m: [3, 2.5, 1.75]}\n",
      "d.yaml");
  ASSERT_TRUE(d.geofence.has_value());
  EXPECT_EQ(d.geofence->max_m[2], 1.75);
  EXPECT_EQ(deployment_environment(d).at("DVPF_GEOFENCE"), "-3,-2.5,0,3,2.5,1.75");
  const std::string hosts = "hosts: [{name: a, address: 10.0.0.1}]\n";
  EXPECT_NE(error_of(hosts + "geofence: {min_m: [0, 0, 0]}").find("geofence.max_m: missing"),
            std::string::npos);
  EXPECT_NE(error_of(hosts + "geofence: {min_m: [0, 0], max_m: [1, 1, 1]}")
                .find("geofence.min_m: expected [x, y, z]"),
            std::string::npos);
  EXPECT_NE(error_of(hosts + "geofence: {min_m: [0, 0, 1], max_m: [1, 1, 1]}")
                .find("geofence.max_m[2]: must be greater than min_m[2]"),
            std::string::npos)
      << error_of(hosts + "geofence: {min_m: [0, 0, 1], max_m: [1, 1, 1]}");
  EXPECT_NE(error_of(hosts + "geofence: {min_m: [0, 0, 0], max_m: [1, 1, 1], radius: 2}")
                .find("geofence.radius"),
            std::string::npos);
}

// Tests that the repository's deployment file and every role launch file parse, and that the
// roles split the nodes as documented: the loop on board (planner on the drone) or the planner
// on the ground, each node in exactly one role of a pairing.
TEST(DeploymentTest, RepositoryDeploymentAndRoleLaunchFilesParse) {
  const fs::path dir = fs::path(DVPF_LAUNCH_REPO_DIR) / "launch";
  const Deployment d = load_deployment(dir / "deployment.yaml");
  EXPECT_EQ(d.host("drone").role, "drone");
  EXPECT_EQ(d.host("ground").role, "ground_station");
  EXPECT_FALSE(d.multicast);
  ASSERT_TRUE(d.geofence.has_value());  // the lab's box, as the simulator's arena
  EXPECT_EQ(deployment_environment(d).at("DVPF_GEOFENCE"), "-2.5,-2.5,0,2.5,2.5,2");
  auto names = [&](const char* file) {
    std::vector<std::string> out;
    for (const NodeSpec& n : load_launch_file(dir / file).nodes) out.push_back(n.name);
    std::sort(out.begin(), out.end());
    return out;
  };
  using V = std::vector<std::string>;
  EXPECT_EQ(names("drone.yaml"),
            (V{"belief_tracker", "perception", "planner", "recorder", "vehicle_link"}));
  EXPECT_EQ(names("ground_station.yaml"), (V{"learner_service", "monitor", "recorder"}));
  EXPECT_EQ(names("drone_planner_on_ground.yaml"),
            (V{"belief_tracker", "perception", "vehicle_link"}));
  EXPECT_EQ(names("ground_station_with_planner.yaml"), (V{"learner_service", "planner"}));
}

}  // namespace
}  // namespace dvpf::launch
