// Tests of the vehicle link parameter file.
#include "dvpf/vehicle_link/params.hpp"

#include <regex>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace dvpf::vehicle_link {
namespace {

// Tests that the shipped default file parses to the built-in defaults.
TEST(ParamsTest, ShippedDefaultsMatchTheBuiltInDefaults) {
  const VehicleLinkParams p =
      load_params(std::string(DVPF_VEHICLE_LINK_SOURCE_DIR) + "/config/vehicle_link.yaml");
  const VehicleLinkParams d;
  EXPECT_EQ(to_yaml(p), to_yaml(d));
}

// Tests that keys override defaults and that a relative world file is resolved.
TEST(ParamsTest, OverridesKeysAndResolvesTheWorldFile) {
  const VehicleLinkParams p = parse_params(R"(
world_file: worlds/a.yaml
start: takeoff
failsafe: {hold_after_s: 0.25, land_after_s: 1.5, relaunch: command}
limits: {max_speed_xy_mps: 1.0}
rates: {camera_hz: 5}
heartbeat_hz: 4
dds: {vendor: fastdds, domain_id: 41}
camera: {position_m: [1, 2, 3]}
geofence: {min_m: [-1, -1, 0], max_m: [1, 1, 1.5], approach_time_s: 0.25}
)",
                                           "test", "/cfg");
  EXPECT_EQ(p.world_file, std::filesystem::path("/cfg/worlds/a.yaml"));
  EXPECT_EQ(p.start, StartMode::kTakeoff);
  EXPECT_DOUBLE_EQ(p.watchdog.hold_after_s, 0.25);
  EXPECT_DOUBLE_EQ(p.watchdog.land_after_s, 1.5);
  EXPECT_EQ(p.watchdog.relaunch, Relaunch::kCommand);
  EXPECT_DOUBLE_EQ(p.watchdog.max_speed_xy_mps, 1.0);
  EXPECT_DOUBLE_EQ(p.watchdog.max_speed_z_mps, 1.0);  // default kept
  EXPECT_DOUBLE_EQ(p.camera_rate_hz, 5.0);
  EXPECT_EQ(p.common.vendor, "fastdds");
  EXPECT_EQ(p.common.domain_id, 41);
  EXPECT_DOUBLE_EQ(p.common.heartbeat_hz, 4.0);
  EXPECT_DOUBLE_EQ(p.camera.p_W_m.z(), 3.0);
  EXPECT_FALSE(p.geofence_from_arena);
  EXPECT_TRUE(p.geofence.enabled);
  EXPECT_DOUBLE_EQ(p.geofence.min_m[0], -1.0);
  EXPECT_DOUBLE_EQ(p.geofence.max_m[2], 1.5);
  EXPECT_DOUBLE_EQ(p.geofence.approach_time_s, 0.25);
  // Round trip through to_yaml.
  const VehicleLinkParams q = parse_params(to_yaml(p), "again", "/elsewhere");
  EXPECT_EQ(to_yaml(q), to_yaml(p));
}

struct BadCase {
  const char* yaml;
  const char* error_regex;
};

// Tests that mistakes are reported with the source and the key path.
TEST(ParamsTest, RejectsMistakesNamingTheKey) {
  const std::vector<BadCase> cases = {
      {"speed: 1", "^src: speed: unknown key"},
      {"failsafe: {hold_s: 1}", "^src: failsafe.hold_s: unknown key"},
      {"failsafe: {hold_after_s: fast}",
       "^src: failsafe.hold_after_s: expected a number, got 'fast'"},
      {"failsafe: {hold_after_s: .nan}", "failsafe.hold_after_s: must be finite"},
      {"failsafe: {hold_after_s: 2, land_after_s: 1}", "WatchdogParams.land_after_s = 1"},
      {"start: flying", "^src: start: 'flying' is not one of"},
      {"failsafe: {relaunch: planner}",
       "^src: failsafe.relaunch: 'planner' is not one of operator, command"},
      {"rates: {camera_hz: -1}", "rates.camera_hz = -1"},
      {"rates: 5", "^src: rates: expected a mapping"},
      {"dds: {domain_id: 300}", "dds.domain_id = 300"},
      {"heartbeat_hz: 500", "^src: heartbeat_hz = 500"},
      {"rates: {heartbeat_hz: 2}", "^src: rates.heartbeat_hz: moved to the top-level key"},
      {"use_sim_time: true", "^src: use_sim_time: must be false: the vehicle link is a time"},
      {"node_name: \"\"", "^src: node_name: must not be empty"},
      {"camera: {position_m: [1, 2]}", "camera.position_m: expected \\[x, y, z\\]"},
      {"time_scale: 0", "time_scale = 0"},
      {"a: [", "^src: YAML syntax error"},
      {"geofence: {min_m: [0, 0, 0]}", "^src: geofence: give both min_m and max_m"},
      {"geofence: {min_m: [0, 0, 0], max_m: [1, 1, 0]}", "^src: geofence.max_m\\[z\\] = 0"},
      {"geofence: {approach_time_s: 0}", "geofence.approach_time_s = 0"},
      {"geofence: {radius: 3}", "^src: geofence.radius: unknown key"},
  };
  for (const BadCase& c : cases) {
    SCOPED_TRACE(c.yaml);
    try {
      parse_params(c.yaml, "src", ".");
      ADD_FAILURE() << "no exception";
    } catch (const ParamsError& e) {
      EXPECT_TRUE(std::regex_search(e.what(), std::regex(c.error_regex))) << e.what();
    }
  }
}

// Tests DVPF_GEOFENCE's form (min then max): it sets the box and ends "from the arena"; bad
// text names the source and changes nothing.
TEST(ParamsTest, GeofenceBoxFromText) {
  VehicleLinkParams p;
  EXPECT_TRUE(p.geofence_from_arena);
  apply_geofence_box("-3, -3.5, 0, 3, 3.5, 2.5", "DVPF_GEOFENCE", p);
  EXPECT_FALSE(p.geofence_from_arena);
  EXPECT_DOUBLE_EQ(p.geofence.min_m[1], -3.5);
  EXPECT_DOUBLE_EQ(p.geofence.max_m[2], 2.5);
  for (const char* bad :
       {"1,2,3", "a,b,c,d,e,f", "0,0,0,1,1,1,1", "0,0,0,1,1,-1", "0,0,0,1,1,inf", "0,0,0,1,1,1x"}) {
    SCOPED_TRACE(bad);
    VehicleLinkParams q;
    try {
      apply_geofence_box(bad, "DVPF_GEOFENCE", q);
      ADD_FAILURE() << "accepted";
    } catch (const ParamsError& e) {
      EXPECT_TRUE(std::regex_search(e.what(), std::regex("^DVPF_GEOFENCE: "))) << e.what();
    }
    EXPECT_TRUE(q.geofence_from_arena);
  }
}

// Tests that an empty document keeps every default and a missing file is an error.
TEST(ParamsTest, EmptyDocumentKeepsDefaultsAndMissingFileThrows) {
  EXPECT_EQ(to_yaml(parse_params("", "empty", ".")), to_yaml(VehicleLinkParams{}));
  EXPECT_THROW(load_params("/nonexistent/vl.yaml"), ParamsError);
}

}  // namespace
}  // namespace dvpf::vehicle_link
