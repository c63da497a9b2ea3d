// The system monitor of `dvpf_topic monitor` (the ground station's view of a deployment): each
// node's heartbeat (dvpf/heartbeat: seen, lost, back; health and detail) and the vehicle
// status (dvpf/vehicle/status: mode, failsafe, armed). Pure logic on the messages and a
// steady clock, so it is tested without DDS; the subcommand feeds it.
//
// A node is LOST when no heartbeat came for `lost_after_s` (3 s: three periods of the 1 Hz
// default, and a heartbeat period is a node parameter); it is back with its next heartbeat,
// and the event says for how long it was gone and how many heartbeats its counter skipped
// (beats sent but not received: a cut link) or whether the counter went back (the node
// restarted). The vehicle is LOST on the same rule for its status.
#pragma once

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "dvpf/msg/messages.hpp"

namespace dvpf::topic {

inline const char* health_name(std::uint8_t h) {
  switch (h) {
    case 0:
      return "ok";
    case 1:
      return "warn";
    case 2:
      return "error";
    default:
      return "unknown";
  }
}

inline const char* mode_name(std::uint8_t m) {
  static constexpr const char* kNames[] = {"idle",    "armed",  "flying", "hold",
                                           "landing", "landed", "error"};
  return m <= msg::kVehicleModeMax ? kNames[m] : "unknown";
}

class SystemMonitor {
 public:
  using Clock = std::chrono::steady_clock;

  /// Throws std::invalid_argument unless lost_after_s > 0.
  explicit SystemMonitor(double lost_after_s) : lost_after_(to_duration(lost_after_s)) {
    if (!(lost_after_s > 0.0)) {
      throw std::invalid_argument("monitor: lost_after_s must be > 0 (got " +
                                  std::to_string(lost_after_s) + ")");
    }
  }

  struct NodeState {
    Clock::time_point last_seen{};
    std::uint64_t counter = 0;
    std::uint64_t beats = 0;
    std::uint64_t missed = 0;    ///< heartbeats its counter skipped
    std::uint64_t restarts = 0;  ///< its counter went back
    std::uint64_t lost = 0;      ///< times it was lost
    double longest_gap_s = 0.0;  ///< between two heartbeats received
    std::uint8_t health = 0;
    std::string detail;
    bool is_lost = false;
  };
  struct VehicleState {
    Clock::time_point last_seen{};
    std::uint64_t statuses = 0;
    std::uint64_t lost = 0;
    msg::VehicleStatus last;
    bool seen = false;
    bool is_lost = false;
  };

  /// Events (one line each) the heartbeat causes: a new node, a node back, a health change.
  std::vector<std::string> on_heartbeat(const msg::Heartbeat& hb, Clock::time_point now) {
    std::vector<std::string> ev;
    const std::string& name = hb.node_name.empty() ? std::string("(unnamed)") : hb.node_name;
    auto [it, added] = nodes_.try_emplace(name);
    NodeState& n = it->second;
    if (added) {
      ev.push_back("node " + name + " up (health " + health_name(hb.health) +
                   (hb.detail.empty() ? "" : ": " + hb.detail) + ")");
    } else {
      const double gap = seconds(now - n.last_seen);
      n.longest_gap_s = std::max(n.longest_gap_s, gap);
      std::string how;
      if (hb.counter < n.counter) {
        ++n.restarts;
        how = "restarted";
      } else if (hb.counter > n.counter + 1) {
        n.missed += hb.counter - n.counter - 1;
        how = std::to_string(hb.counter - n.counter - 1) + " heartbeats missed";
      }
      if (n.is_lost) {
        ev.push_back("node " + name + " back after " + fixed(gap) + " s" +
                     (how.empty() ? "" : " (" + how + ")"));
      } else if (how == "restarted") {
        ev.push_back("node " + name + " restarted (its heartbeat counter went back)");
      }
      if (hb.health != n.health) {
        ev.push_back("node " + name + " health " + health_name(n.health) + " -> " +
                     health_name(hb.health) + (hb.detail.empty() ? "" : ": " + hb.detail));
      }
    }
    n.is_lost = false;
    n.last_seen = now;
    n.counter = hb.counter;
    n.health = hb.health;
    n.detail = hb.detail;
    ++n.beats;
    return ev;
  }

  /// Events the status causes: the vehicle seen or back, a mode or failsafe change.
  std::vector<std::string> on_status(const msg::VehicleStatus& st, Clock::time_point now) {
    std::vector<std::string> ev;
    VehicleState& v = vehicle_;
    if (!v.seen) {
      ev.push_back(std::string("vehicle ") + mode_name(st.mode) +
                   (st.failsafe_active ? ", FAILSAFE" : ""));
    } else {
      if (v.is_lost) {
        ev.push_back("vehicle status back after " + fixed(seconds(now - v.last_seen)) + " s");
      }
      if (st.mode != v.last.mode) {
        ev.push_back(std::string("vehicle ") + mode_name(v.last.mode) + " -> " +
                     mode_name(st.mode) + (st.message.empty() ? "" : " (" + st.message + ")"));
      }
      if (st.failsafe_active != v.last.failsafe_active) {
        ev.push_back(std::string("vehicle failsafe ") + (st.failsafe_active ? "ON" : "off"));
      }
    }
    v.seen = true;
    v.is_lost = false;
    v.last_seen = now;
    v.last = st;
    ++v.statuses;
    return ev;
  }

  /// Events of silence: nodes (and the vehicle status) not heard for lost_after_s.
  std::vector<std::string> tick(Clock::time_point now) {
    std::vector<std::string> ev;
    for (auto& [name, n] : nodes_) {
      if (!n.is_lost && now - n.last_seen > lost_after_) {
        n.is_lost = true;
        ++n.lost;
        ev.push_back("node " + name + " LOST (no heartbeat for " +
                     fixed(seconds(now - n.last_seen)) + " s)");
      }
    }
    if (vehicle_.seen && !vehicle_.is_lost && now - vehicle_.last_seen > lost_after_) {
      vehicle_.is_lost = true;
      ++vehicle_.lost;
      ev.push_back("vehicle status LOST (none for " + fixed(seconds(now - vehicle_.last_seen)) +
                   " s)");
    }
    return ev;
  }

  /// The current view: a line per node, then the vehicle.
  std::string table(Clock::time_point now) const {
    std::ostringstream o;
    char line[256];
    std::snprintf(line, sizeof line, "%-24s %-6s %-7s %8s %8s %6s %6s %s\n", "node", "state",
                  "health", "age_s", "beats", "missed", "lost", "detail");
    o << line;
    for (const auto& [name, n] : nodes_) {
      std::snprintf(line, sizeof line, "%-24s %-6s %-7s %8.1f %8llu %6llu %6llu %s\n", name.c_str(),
                    n.is_lost ? "LOST" : "up", health_name(n.health), seconds(now - n.last_seen),
                    static_cast<unsigned long long>(n.beats),
                    static_cast<unsigned long long>(n.missed),
                    static_cast<unsigned long long>(n.lost), n.detail.c_str());
      o << line;
    }
    if (vehicle_.seen) {
      const msg::VehicleStatus& s = vehicle_.last;
      std::snprintf(line, sizeof line,
                    "vehicle: %s%s, %s, battery %.0f %%, last command %.2f s ago, status %.1f s "
                    "ago%s\n",
                    mode_name(s.mode), s.failsafe_active ? " (FAILSAFE)" : "",
                    s.armed ? "armed" : "disarmed", 100.0 * s.battery_fraction,
                    s.last_command_age_s, seconds(now - vehicle_.last_seen),
                    vehicle_.is_lost ? " LOST" : "");
      o << line;
    } else {
      o << "vehicle: no status yet\n";
    }
    return o.str();
  }

  const std::map<std::string, NodeState>& nodes() const { return nodes_; }
  const VehicleState& vehicle() const { return vehicle_; }

 private:
  static Clock::duration to_duration(double s) {
    return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
  }
  static double seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }
  static std::string fixed(double s) {
    char b[32];
    std::snprintf(b, sizeof b, "%.1f", s);
    return b;
  }

  Clock::duration lost_after_;
  std::map<std::string, NodeState> nodes_;
  VehicleState vehicle_;
};

}  // namespace dvpf::topic
