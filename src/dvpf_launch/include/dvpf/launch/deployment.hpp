// Deployment files: which hosts run DVPF and how their DDS participants find each other.
// From one file, every host gets generated DDS configuration (unicast peers, no multicast,
// its own address), for both vendors; nothing is hand-edited per host.
//
//   name: lab                        # optional, shown in messages
//   multicast: false                 # default false: discovery by unicast peers only
//   participants_per_host: 32        # default 32: DDS participants (nodes and tools) one host
//                                    # may run; sizes the unicast discovery port range
//   hosts:
//     - name: drone                  # required, unique, [A-Za-z0-9_.-]+
//       address: 198.18.0.1          # required: the IPv4 address the others reach it at
//       role: drone                  # optional: drone | ground_station (documentation)
//     - name: ground
//       address: 198.18.0.2
//       role: ground_station
//   geofence:                        # optional: the box the vehicle link keeps the vehicle in
//     min_m: [-2.5, -2.5, 0.0]       #   (world frame, m; min < max on every axis); dvpf_launch
//     max_m: [2.5, 2.5, 2.0]         #   gives it to every node as DVPF_GEOFENCE
//
// Unknown keys and wrong types are errors naming the file and the key path.
#pragma once

#include <array>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace dvpf::launch {

struct DeploymentHost {
  std::string name;
  std::string address;  ///< dotted IPv4
  std::string role;     ///< may be empty
};

struct DeploymentGeofence {
  std::array<double, 3> min_m{};
  std::array<double, 3> max_m{};
};

struct Deployment {
  std::string name;
  std::filesystem::path source;
  bool multicast = false;
  int participants_per_host = 32;
  std::vector<DeploymentHost> hosts;
  std::optional<DeploymentGeofence> geofence;

  /// The host called `name`. Throws LaunchError naming the file and the known hosts.
  const DeploymentHost& host(std::string_view host_name) const;
};

/// Parses YAML text (`source` names it in errors). Throws LaunchError.
Deployment parse_deployment(std::string_view yaml, const std::filesystem::path& source);
/// Reads and parses a file. Throws LaunchError.
Deployment load_deployment(const std::filesystem::path& path);

/// DDS Security files of one participant, from a dvpf_keystore folder: the CA, the signed
/// governance, and the identity NAME (certificate, key, signed permissions).
struct SecurityIdentity {
  std::filesystem::path keystore;  ///< absolute
  std::string name;

  std::filesystem::path ca() const { return keystore / "ca" / "ca.pem"; }
  std::filesystem::path governance() const { return keystore / "governance.p7s"; }
  std::filesystem::path certificate() const { return keystore / name / "cert.pem"; }
  std::filesystem::path private_key() const { return keystore / name / "key.pem"; }
  std::filesystem::path permissions() const { return keystore / name / "permissions.p7s"; }
  /// Throws LaunchError naming the identity and the first file that is missing or unreadable
  /// (so a node asked for security never starts without it).
  void check() const;
};

/// Cyclone DDS configuration (XML) for the participants on `host`: its address as the one
/// interface, every host of the deployment as a unicast peer, multicast as the file says,
/// automatic participant indices up to participants_per_host; with `security`, the DDS
/// Security plugins with that identity. Cyclone applies it after the transport's built-in
/// settings (CYCLONEDDS_URI is appended to them).
std::string cyclonedds_config(const Deployment& d, std::string_view host,
                              const SecurityIdentity* security = nullptr);

/// Fast DDS XML profile (the default participant profile) for `host`: every host as an
/// initial peer over the participants_per_host port range, metatraffic and user data on the
/// host's address (unicast, so no multicast); with `security`, the builtin PKI-DH,
/// Access-Permissions and AES-GCM-GMAC plugins with that identity.
std::string fastdds_profile(const Deployment& d, std::string_view host,
                            const SecurityIdentity* security = nullptr);

/// The environment of every node on a host of the deployment apart from DDS: DVPF_GEOFENCE
/// ("x0,y0,z0,x1,y1,z1", read by the vehicle link) when the deployment has a geofence.
std::map<std::string, std::string> deployment_environment(const Deployment& d);

/// Writes both files into `dir` (created) and returns the environment that makes a DVPF
/// node or tool on that host use them: CYCLONEDDS_URI, FASTRTPS_DEFAULT_PROFILES_FILE,
/// DVPF_FASTDDS_PEERS_RANGE.
std::map<std::string, std::string> write_dds_config(const Deployment& d, std::string_view host,
                                                    const std::filesystem::path& dir,
                                                    const SecurityIdentity* security = nullptr);

}  // namespace dvpf::launch
