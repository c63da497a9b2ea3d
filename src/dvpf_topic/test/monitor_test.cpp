// SystemMonitor (dvpf_topic monitor's logic): a node up, lost after the silence, back with
// the heartbeats it missed or restarted; health and vehicle mode changes; the table.
#include "dvpf/topic/monitor.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <vector>

namespace dvpf::topic {
namespace {

using namespace std::chrono_literals;
using Clock = SystemMonitor::Clock;

msg::Heartbeat beat(const std::string& name, std::uint64_t counter, std::uint8_t health = 0,
                    const std::string& detail = "") {
  msg::Heartbeat h;
  h.node_name = name;
  h.counter = counter;
  h.health = health;
  h.detail = detail;
  return h;
}

bool has(const std::vector<std::string>& ev, const std::string& what) {
  for (const auto& e : ev) {
    if (e.find(what) != std::string::npos) return true;
  }
  return false;
}

TEST(SystemMonitorTest, NodeUpLostAndBackWithTheHeartbeatsItMissed) {
  SystemMonitor m(3.0);
  const Clock::time_point t0{};
  EXPECT_TRUE(has(m.on_heartbeat(beat("planner", 1), t0), "node planner up"));
  EXPECT_TRUE(m.on_heartbeat(beat("planner", 2), t0 + 1s).empty());
  EXPECT_TRUE(m.tick(t0 + 3s).empty());  // 2 s of silence: not lost yet
  const auto lost = m.tick(t0 + 4100ms);
  ASSERT_EQ(lost.size(), 1U);
  EXPECT_TRUE(has(lost, "node planner LOST (no heartbeat for 3.1 s)"));
  EXPECT_TRUE(m.tick(t0 + 5s).empty());  // said once
  EXPECT_TRUE(m.nodes().at("planner").is_lost);
  // Back after a cut: the beats sent meanwhile never arrived.
  const auto back = m.on_heartbeat(beat("planner", 7), t0 + 6s);
  EXPECT_TRUE(has(back, "node planner back after 5.0 s (4 heartbeats missed)"));
  const auto& n = m.nodes().at("planner");
  EXPECT_FALSE(n.is_lost);
  EXPECT_EQ(n.missed, 4U);
  EXPECT_EQ(n.lost, 1U);
  EXPECT_EQ(n.beats, 3U);
  EXPECT_DOUBLE_EQ(n.longest_gap_s, 5.0);
  // Restarted: its counter begins again.
  EXPECT_TRUE(has(m.on_heartbeat(beat("planner", 1), t0 + 7s), "restarted"));
  EXPECT_EQ(m.nodes().at("planner").restarts, 1U);
}

TEST(SystemMonitorTest, HealthAndVehicleChangesAndTheTable) {
  SystemMonitor m(3.0);
  const Clock::time_point t0{};
  m.on_heartbeat(beat("vehicle_link", 1), t0);
  EXPECT_TRUE(has(m.on_heartbeat(beat("vehicle_link", 2, 2, "emergency stop"), t0 + 1s),
                  "health ok -> error: emergency stop"));
  msg::VehicleStatus st;
  st.mode = static_cast<std::uint8_t>(msg::VehicleMode::kFlying);
  EXPECT_TRUE(has(m.on_status(st, t0), "vehicle flying"));
  st.mode = static_cast<std::uint8_t>(msg::VehicleMode::kHold);
  st.failsafe_active = true;
  const auto ev = m.on_status(st, t0 + 1s);
  EXPECT_TRUE(has(ev, "vehicle flying -> hold"));
  EXPECT_TRUE(has(ev, "vehicle failsafe ON"));
  EXPECT_TRUE(has(m.tick(t0 + 5s), "vehicle status LOST"));
  const std::string table = m.table(t0 + 5s);
  EXPECT_NE(table.find("vehicle_link"), std::string::npos) << table;
  EXPECT_NE(table.find("LOST"), std::string::npos) << table;
  EXPECT_NE(table.find("hold (FAILSAFE)"), std::string::npos) << table;
  EXPECT_TRUE(has(m.on_status(st, t0 + 6s), "vehicle status back after 5.0 s"));
}

TEST(SystemMonitorTest, RefusesANonPositiveLostAfter) {
  EXPECT_THROW(SystemMonitor(0.0), std::invalid_argument);
  EXPECT_THROW(SystemMonitor(-1.0), std::invalid_argument);
}

}  // namespace
}  // namespace dvpf::topic
