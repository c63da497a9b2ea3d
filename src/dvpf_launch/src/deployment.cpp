#include "dvpf/launch/deployment.hpp"

#include <arpa/inet.h>

#include <cmath>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <system_error>

#include <yaml-cpp/yaml.h>

#include "dvpf/launch/launch_file.hpp"
#include "launch_reader.hpp"

namespace dvpf::launch {
namespace {

namespace fs = std::filesystem;

using detail::Reader;

bool is_ipv4(const std::string& s) {
  in_addr a{};
  return inet_pton(AF_INET, s.c_str(), &a) == 1;
}

// The plugins of Debian's Cyclone DDS package (DDS_NOTES: give full paths).
constexpr const char* kCycloneSecurityDir = "/usr/lib/x86_64-linux-gnu/libddsc0debian/";

}  // namespace

void SecurityIdentity::check() const {
  for (const fs::path& f : {ca(), governance(), certificate(), private_key(), permissions()}) {
    std::ifstream in(f);
    if (!in) {
      throw LaunchError("security: identity '" + name + "': " + f.string() +
                        " is missing or unreadable (make it with: dvpf_keystore identity " +
                        keystore.string() + " " + name + ")");
    }
  }
}

const DeploymentHost& Deployment::host(std::string_view host_name) const {
  for (const DeploymentHost& h : hosts) {
    if (h.name == host_name) return h;
  }
  std::string known;
  for (const DeploymentHost& h : hosts) known += (known.empty() ? "" : ", ") + h.name;
  throw LaunchError(source.string() + ": no host '" + std::string(host_name) +
                    "' in the deployment (hosts: " + known + ")");
}

Deployment parse_deployment(std::string_view yaml, const fs::path& source) {
  Reader r(source.string());
  const YAML::Node root = r.load(std::string(yaml));
  Deployment d;
  d.source = source;
  r.check_keys(root, "", {"name", "multicast", "participants_per_host", "hosts", "geofence"});
  if (root["name"]) d.name = r.string(root["name"], "name");
  if (root["multicast"])
    d.multicast = r.value<bool>(root["multicast"], "multicast", "true or false");
  if (root["participants_per_host"]) {
    d.participants_per_host =
        r.value<int>(root["participants_per_host"], "participants_per_host", "an integer");
    if (d.participants_per_host < 1 || d.participants_per_host > 100) {
      r.fail("participants_per_host", "must be in [1, 100]");
    }
  }
  const YAML::Node hosts = root["hosts"];
  if (!hosts) r.fail("hosts", "missing (a list of hosts)");
  if (!hosts.IsSequence() || hosts.size() == 0) r.fail("hosts", "expected a non-empty list");
  static const std::regex kName("[A-Za-z0-9_.-]+");
  std::set<std::string> names, addresses;
  for (std::size_t i = 0; i < hosts.size(); ++i) {
    const YAML::Node n = hosts[i];
    const std::string path = "hosts[" + std::to_string(i) + "]";
    r.check_keys(n, path, {"name", "address", "role"});
    DeploymentHost h;
    if (!n["name"]) r.fail(path + ".name", "missing");
    h.name = r.string(n["name"], path + ".name");
    if (!std::regex_match(h.name, kName)) {
      r.fail(path + ".name", "'" + h.name + "' is not [A-Za-z0-9_.-]+");
    }
    if (!names.insert(h.name).second) r.fail(path + ".name", "'" + h.name + "' appears twice");
    if (!n["address"]) r.fail(path + ".address", "missing");
    h.address = r.string(n["address"], path + ".address");
    if (!is_ipv4(h.address))
      r.fail(path + ".address", "'" + h.address + "' is not an IPv4 address");
    if (!addresses.insert(h.address).second) {
      r.fail(path + ".address", "'" + h.address + "' is used by two hosts");
    }
    if (n["role"]) {
      h.role = r.string(n["role"], path + ".role");
      if (h.role != "drone" && h.role != "ground_station") {
        r.fail(path + ".role", "'" + h.role + "' is not one of drone, ground_station");
      }
    }
    d.hosts.push_back(h);
  }
  if (const YAML::Node g = root["geofence"]) {
    r.check_keys(g, "geofence", {"min_m", "max_m"});
    DeploymentGeofence fence;
    for (const auto& [key, out] : {std::pair{"min_m", &fence.min_m}, {"max_m", &fence.max_m}}) {
      const std::string path = std::string("geofence.") + key;
      const YAML::Node v = g[key];
      if (!v) r.fail(path, "missing ([x, y, z] in metres)");
      if (!v.IsSequence() || v.size() != 3) r.fail(path, "expected [x, y, z] in metres");
      for (std::size_t i = 0; i < 3; ++i) {
        (*out)[i] = r.value<double>(v[i], path + "[" + std::to_string(i) + "]", "a number");
        if (!std::isfinite((*out)[i])) r.fail(path + "[" + std::to_string(i) + "]", "not finite");
      }
    }
    for (std::size_t i = 0; i < 3; ++i) {
      if (!(fence.min_m[i] < fence.max_m[i])) {
        r.fail("geofence.max_m[" + std::to_string(i) + "]",
               "must be greater than min_m[" + std::to_string(i) + "]");
      }
    }
    d.geofence = fence;
  }
  return d;
}

std::map<std::string, std::string> deployment_environment(const Deployment& d) {
  std::map<std::string, std::string> env;
  if (d.geofence) {
    std::ostringstream box;
    box.precision(17);
    const DeploymentGeofence& g = *d.geofence;
    box << g.min_m[0] << ',' << g.min_m[1] << ',' << g.min_m[2] << ',' << g.max_m[0] << ','
        << g.max_m[1] << ',' << g.max_m[2];
    env["DVPF_GEOFENCE"] = box.str();
  }
  return env;
}

Deployment load_deployment(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw LaunchError(path.string() + ": cannot read the deployment file");
  std::stringstream s;
  s << in.rdbuf();
  return parse_deployment(s.str(), path);
}

std::string cyclonedds_config(const Deployment& d, std::string_view host,
                              const SecurityIdentity* security) {
  const DeploymentHost& self = d.host(host);
  std::ostringstream x;
  x << "<CycloneDDS><Domain id=\"any\"><General><Interfaces>"
    << "<NetworkInterface address=\"" << self.address << "\"/></Interfaces>"
    << "<AllowMulticast>" << (d.multicast ? "true" : "false") << "</AllowMulticast></General>"
    << "<Discovery><ParticipantIndex>auto</ParticipantIndex>"
    << "<MaxAutoParticipantIndex>" << d.participants_per_host - 1 << "</MaxAutoParticipantIndex>"
    << "<Peers>";
  for (const DeploymentHost& h : d.hosts) x << "<Peer address=\"" << h.address << "\"/>";
  x << "</Peers></Discovery>";
  if (security != nullptr) {
    auto lib = [](const char* plugin, const char* init, const char* fini) {
      return std::string("<Library path=\"") + kCycloneSecurityDir + "libdds_security_" + plugin +
             ".so\" initFunction=\"" + init + "\" finalizeFunction=\"" + fini + "\"/>";
    };
    auto file = [](const fs::path& p) { return "file:" + p.string(); };
    x << "<Security><Authentication>"
      << lib("auth", "init_authentication", "finalize_authentication") << "<IdentityCA>"
      << file(security->ca()) << "</IdentityCA><IdentityCertificate>"
      << file(security->certificate()) << "</IdentityCertificate><PrivateKey>"
      << file(security->private_key()) << "</PrivateKey></Authentication><AccessControl>"
      << lib("ac", "init_access_control", "finalize_access_control") << "<PermissionsCA>"
      << file(security->ca()) << "</PermissionsCA><Governance>" << file(security->governance())
      << "</Governance><Permissions>" << file(security->permissions())
      << "</Permissions></AccessControl><Cryptographic>"
      << lib("crypto", "init_crypto", "finalize_crypto") << "</Cryptographic></Security>";
  }
  x << "</Domain></CycloneDDS>";
  return x.str();
}

std::string fastdds_profile(const Deployment& d, std::string_view host,
                            const SecurityIdentity* security) {
  const DeploymentHost& self = d.host(host);
  auto locator = [](const std::string& address) {
    return "<locator><udpv4><address>" + address + "</address></udpv4></locator>";
  };
  std::ostringstream x;
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<!-- Generated by dvpf_launch from " << d.source.filename().string() << " for host "
    << self.name << "; do not edit. -->\n"
    << "<dds xmlns=\"http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles\"><profiles>\n"
    << "<participant profile_name=\"dvpf_" << self.name << "\" is_default_profile=\"true\">"
    << "<rtps>\n<builtin>\n<initialPeersList>";
  for (const DeploymentHost& h : d.hosts) x << locator(h.address);
  x << "</initialPeersList>\n<metatrafficUnicastLocatorList>" << locator(self.address)
    << "</metatrafficUnicastLocatorList>\n";
  if (d.multicast) {
    x << "<metatrafficMulticastLocatorList>" << locator("239.255.0.1")
      << "</metatrafficMulticastLocatorList>\n";
  }
  x << "</builtin>\n<defaultUnicastLocatorList>" << locator(self.address)
    << "</defaultUnicastLocatorList>\n"
    << "<participantID>-1</participantID>\n";
  if (security != nullptr) {
    auto prop = [&](const std::string& name, const std::string& value) {
      x << "<property><name>" << name << "</name><value>" << value << "</value></property>\n";
    };
    auto uri = [](const fs::path& p) { return "file://" + p.string(); };  // file:///abs
    x << "<propertiesPolicy><properties>\n";
    prop("dds.sec.auth.plugin", "builtin.PKI-DH");
    prop("dds.sec.auth.builtin.PKI-DH.identity_ca", uri(security->ca()));
    prop("dds.sec.auth.builtin.PKI-DH.identity_certificate", uri(security->certificate()));
    prop("dds.sec.auth.builtin.PKI-DH.private_key", uri(security->private_key()));
    prop("dds.sec.access.plugin", "builtin.Access-Permissions");
    prop("dds.sec.access.builtin.Access-Permissions.permissions_ca", uri(security->ca()));
    prop("dds.sec.access.builtin.Access-Permissions.governance", uri(security->governance()));
    prop("dds.sec.access.builtin.Access-Permissions.permissions", uri(security->permissions()));
    prop("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
    x << "</properties></propertiesPolicy>\n";
  }
  x << "</rtps></participant>\n</profiles></dds>\n";
  return x.str();
}

std::map<std::string, std::string> write_dds_config(const Deployment& d, std::string_view host,
                                                    const fs::path& dir,
                                                    const SecurityIdentity* security) {
  if (security != nullptr) security->check();
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec)
    throw LaunchError(dir.string() +
                      ": cannot create the DDS configuration folder: " + ec.message());
  const fs::path cyclone = fs::absolute(dir / "cyclonedds.xml");
  const fs::path fast = fs::absolute(dir / "fastdds.xml");
  for (const auto& [path, text] : {std::pair{cyclone, cyclonedds_config(d, host, security)},
                                   std::pair{fast, fastdds_profile(d, host, security)}}) {
    std::ofstream out(path);
    out << text << "\n";
    if (!out) throw LaunchError(path.string() + ": cannot write the DDS configuration");
  }
  // An initial peer without a port is announced to the well-known ports of participant ids
  // [0, range): the Fast DDS backend sets its UDP transport's maxInitialPeersRange from
  // DVPF_FASTDDS_PEERS_RANGE (the transport is built in code, so the XML cannot set it).
  return {{"CYCLONEDDS_URI", "file://" + cyclone.string()},
          {"FASTRTPS_DEFAULT_PROFILES_FILE", fast.string()},
          {"DVPF_FASTDDS_PEERS_RANGE", std::to_string(d.participants_per_host)}};
}

}  // namespace dvpf::launch
