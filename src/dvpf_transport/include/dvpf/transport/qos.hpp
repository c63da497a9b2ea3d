// QoS profiles of DVPF topics (vendor neutral; each backend maps them onto its DDS QoS).
#pragma once

#include <chrono>

namespace dvpf::transport {

using Duration = std::chrono::nanoseconds;

enum class Reliability { kBestEffort, kReliable };
enum class Durability { kVolatile, kTransientLocal };

/// History is always KEEP_LAST(depth). A zero deadline means none.
struct Qos {
  Reliability reliability = Reliability::kReliable;
  Durability durability = Durability::kVolatile;
  int depth = 1;
  Duration deadline = Duration::zero();

  /// Sensor streams (pose, clouds, belief): best effort, volatile, keep last `depth`.
  static Qos sensor(int depth = 5) {
    return {Reliability::kBestEffort, Durability::kVolatile, depth, Duration::zero()};
  }
  /// Commands: reliable, volatile, keep last 1, with a deadline (missed deadlines are counted
  /// by subscribers). Publisher and subscriber must use the same deadline.
  static Qos command(Duration deadline = std::chrono::milliseconds(500)) {
    return {Reliability::kReliable, Durability::kVolatile, 1, deadline};
  }
  /// Models and fields that late joiners need (transition model, policy field): reliable,
  /// transient local, keep last 1.
  static Qos latched_model() {
    return {Reliability::kReliable, Durability::kTransientLocal, 1, Duration::zero()};
  }
  /// Status and heartbeats: reliable, volatile, keep last `depth`.
  static Qos status(int depth = 10) {
    return {Reliability::kReliable, Durability::kVolatile, depth, Duration::zero()};
  }
  /// Request / reply topics of a service (see service.hpp). Both transient local, so a
  /// request or reply written while the other side has matched only half-way (the writer
  /// saw the reader, the reader not yet the writer) is still delivered.
  static Qos service_request() {
    return {Reliability::kReliable, Durability::kTransientLocal, 64, Duration::zero()};
  }
  static Qos service_reply() {
    return {Reliability::kReliable, Durability::kTransientLocal, 64, Duration::zero()};
  }

  bool operator==(const Qos&) const = default;
};

}  // namespace dvpf::transport
