// What every transport backend's participant must do, written once and called by each backend's
// own test (the role of ROS 2's rmw conformance tests). Names dvpf_transport types: the consumer
// links dvpf_transport and its backend.
#pragma once

#include <gtest/gtest.h>

#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <thread>

#include "dvpf/testing/messages.hpp"
#include "dvpf/transport/domain_lease.hpp"
#include "dvpf/transport/error.hpp"
#include "dvpf/transport/options.hpp"
#include "dvpf/transport/participant.hpp"

namespace dvpf::testing {

/// Makes a participant of the backend under test on `domain_id`.
using MakeParticipant =
    std::function<std::unique_ptr<transport::Participant>(const transport::ParticipantOptions&)>;

namespace detail {
inline std::unique_ptr<transport::Participant> on_leased_domain(
    const MakeParticipant& make, const transport::DomainLease& lease) {
  transport::ParticipantOptions o;
  o.domain_id = lease.id();
  return make(o);
}
}  // namespace detail

/// A loopback on a leased domain: one pose written, the same pose read (every field).
inline void expect_loopback_pose(const MakeParticipant& make, const std::string& vendor) {
  using namespace std::chrono_literals;
  const transport::DomainLease lease;
  auto p = detail::on_leased_domain(make, lease);
  EXPECT_EQ(p->vendor(), vendor);
  auto sub = p->create_subscriber<msg::PoseStamped>("dvpf/test/pose", transport::Qos::status());
  auto pub = p->create_publisher<msg::PoseStamped>("dvpf/test/pose", transport::Qos::status());
  ASSERT_TRUE(pub->wait_for_subscribers(1, 5s));
  const auto m = msg::testing::random_message<msg::PoseStamped>(3);
  ASSERT_TRUE(pub->publish(m));
  auto got = sub->wait_take(5s);
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(msg::testing::first_difference(m, *got), "");
}

/// A command subscriber counts missed deadlines once its publisher goes quiet.
inline void expect_deadline_miss_counted(const MakeParticipant& make) {
  using namespace std::chrono_literals;
  const transport::DomainLease lease;
  auto p = detail::on_leased_domain(make, lease);
  auto sub =
      p->create_subscriber<msg::VelocityCommand>("dvpf/test/cmd", transport::Qos::command(50ms));
  auto pub =
      p->create_publisher<msg::VelocityCommand>("dvpf/test/cmd", transport::Qos::command(50ms));
  ASSERT_TRUE(pub->wait_for_subscribers(1, 5s));
  ASSERT_TRUE(pub->publish(msg::VelocityCommand{}));
  ASSERT_TRUE(sub->wait_take(5s).has_value());
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  while (sub->stats().deadline_missed == 0 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(5ms);
  }
  EXPECT_GT(sub->stats().deadline_missed, 0U);
}

/// Reusing a topic name with another type is a TransportError.
inline void expect_topic_type_mismatch_throws(const MakeParticipant& make) {
  const transport::DomainLease lease;
  auto p = detail::on_leased_domain(make, lease);
  auto pub = p->create_publisher<msg::PoseStamped>("dvpf/test/t", transport::Qos::sensor());
  EXPECT_THROW(p->create_subscriber<msg::Heartbeat>("dvpf/test/t", transport::Qos::sensor()),
               transport::TransportError);
}

}  // namespace dvpf::testing
