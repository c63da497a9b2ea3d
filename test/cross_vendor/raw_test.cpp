// Raw (serialized) samples and discovery across vendors (dvpf/transport/raw.hpp): a typed
// writer of one vendor read raw by the other (and by its own vendor), raw bytes written by one
// vendor read typed by the other, the neutral CDR codec (dvpf/msg/cdr.hpp) byte for byte
// against both vendors' serializers, and discovery of the other vendor's endpoints with their
// type names and QoS. Each test leases its DDS domain (DomainLease).
#include <gtest/gtest.h>

#include <chrono>
#include <string>

#include "dvpf/msg/cdr.hpp"
#include "dvpf/testing/messages.hpp"
#include "dvpf/transport/domain_lease.hpp"
#include "dvpf/transport/factory.hpp"

namespace dvpf::transport {
namespace {

using namespace std::chrono_literals;

struct Pair {
  Vendor writer;
  Vendor reader;
  const char* name;
};

class RawTest : public ::testing::TestWithParam<Pair> {};

// The body bytes agree; the options bytes (2..3) and up to 3 trailing padding bytes may differ
// (Cyclone pads samples to a multiple of 4 and says how much in the options).
// Fast DDS does not zero alignment padding (seen: a Fast DDS writer and reader in one process
// carried leftover bytes there), so with a Fast DDS writer only sizes and header are compared
// byte-wise; the decoded message is compared in every case.
::testing::AssertionResult same_cdr(const std::vector<std::uint8_t>& wire,
                                    const std::vector<std::uint8_t>& ours, bool bytewise) {
  if (wire.size() < ours.size() || wire.size() > ours.size() + 3) {
    return ::testing::AssertionFailure()
           << "size " << wire.size() << " on the wire, " << ours.size() << " encoded";
  }
  if (wire[0] != ours[0] || wire[1] != ours[1]) {
    return ::testing::AssertionFailure() << "encapsulation differs";
  }
  for (std::size_t i = 4; bytewise && i < ours.size(); ++i) {
    if (wire[i] != ours[i]) return ::testing::AssertionFailure() << "byte " << i << " differs";
  }
  return ::testing::AssertionSuccess();
}

template <class T>
void typed_to_raw(const Pair& pr) {
  const DomainLease lease;
  const int domain = lease.id();
  auto wp = make_participant({pr.writer, domain, "typed_writer"});
  auto rp = make_participant({pr.reader, domain, "raw_reader"});
  auto raw = rp->create_raw_reader("dvpf/it/raw", msg::MsgTraits<T>::name, Qos::status(10));
  auto pub = wp->create_publisher<T>("dvpf/it/raw", Qos::status(10));
  ASSERT_TRUE(pub->wait_for_subscribers(1, 20s));
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  while (raw->matched() < 1 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(1ms);
  }
  ASSERT_EQ(raw->matched(), 1);
  for (std::size_t len : {std::size_t{0}, std::size_t{5}}) {
    const T sent = msg::testing::random_message<T>(77 + len, len);
    ASSERT_TRUE(pub->publish(sent));
    const auto got = raw->wait_take(20s);
    ASSERT_TRUE(got.has_value()) << msg::MsgTraits<T>::name;
    EXPECT_TRUE(same_cdr(got->bytes, msg::cdr::encode(sent), pr.writer == Vendor::kCycloneDds))
        << msg::MsgTraits<T>::name;
    EXPECT_EQ(msg::testing::first_difference(sent, msg::cdr::decode<T>(got->bytes)), "");
    EXPECT_GT(got->received_ns, 0);
  }
}

template <class T>
void raw_to_typed(const Pair& pr) {
  const DomainLease lease;
  const int domain = lease.id();
  auto wp = make_participant({pr.writer, domain, "raw_writer"});
  auto rp = make_participant({pr.reader, domain, "typed_reader"});
  SubscriberOptions<T> opt;
  opt.validate = false;
  auto sub = rp->create_subscriber<T>("dvpf/it/raw", Qos::status(10), opt);
  auto raw = wp->create_raw_writer("dvpf/it/raw", msg::MsgTraits<T>::name, Qos::status(10));
  ASSERT_TRUE(sub->wait_for_publishers(1, 20s));
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  while (raw->matched() < 1 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(1ms);
  }
  ASSERT_EQ(raw->matched(), 1);
  const T sent = msg::testing::random_message<T>(91, 4);
  ASSERT_TRUE(raw->write(msg::cdr::encode(sent)));
  const auto got = sub->wait_take(20s);
  ASSERT_TRUE(got.has_value()) << msg::MsgTraits<T>::name;
  EXPECT_EQ(msg::testing::first_difference(sent, *got), "");
  const std::vector<std::uint8_t> garbage = {0x00, 0x01, 0x00, 0x00, 0x01};
  if (pr.writer == Vendor::kCycloneDds) {
    EXPECT_FALSE(raw->write(garbage));  // the Cyclone raw writer decodes first
  }
}

// Tests that typed samples of several types are read raw: the bytes are the CDR the neutral
// codec writes (header included) and decode to the message sent.
TEST_P(RawTest, TypedSamplesReadRawAreTheCodecsBytes) {
  typed_to_raw<msg::PoseStamped>(GetParam());
  typed_to_raw<msg::VehicleStatus>(GetParam());
  typed_to_raw<msg::PointCloud>(GetParam());
  typed_to_raw<msg::LearnerRequest>(GetParam());
  typed_to_raw<msg::TransitionModel>(GetParam());
}

// Tests that raw bytes written by one vendor arrive typed and intact at the other.
TEST_P(RawTest, RawSamplesArriveTyped) {
  raw_to_typed<msg::Odometry>(GetParam());
  raw_to_typed<msg::SparseBelief>(GetParam());
  raw_to_typed<msg::LearnerReply>(GetParam());
}

// Tests that discovery reports the other participant's writer and reader with topic, type
// name, QoS (reliability, durability, deadline) and its vendor.
TEST_P(RawTest, DiscoveryReportsTopicsTypesQosAndVendor) {
  const Pair pr = GetParam();
  const DomainLease lease;
  const int domain = lease.id();
  auto wp = make_participant({pr.writer, domain, "endpoints"});
  auto dp = make_participant({pr.reader, domain, "observer"});
  auto pub = wp->create_publisher<msg::PoseStamped>("dvpf/it/pose", Qos::sensor(5));
  auto sub = wp->create_subscriber<msg::VelocityCommand>("dvpf/it/cmd", Qos::command(200ms));
  std::vector<EndpointInfo> seen;
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  const auto find = [&](const std::string& topic) -> const EndpointInfo* {
    for (const auto& e : seen) {
      if (e.topic == topic) return &e;
    }
    return nullptr;
  };
  while (std::chrono::steady_clock::now() < deadline) {
    seen = dp->discovered_endpoints();
    if (find("dvpf/it/pose") && find("dvpf/it/cmd")) break;
    std::this_thread::sleep_for(10ms);
  }
  const EndpointInfo* w = find("dvpf/it/pose");
  const EndpointInfo* r = find("dvpf/it/cmd");
  ASSERT_NE(w, nullptr);
  ASSERT_NE(r, nullptr);
  EXPECT_TRUE(w->is_writer);
  EXPECT_EQ(w->type_name, "dvpf_msgs::PoseStamped");
  EXPECT_EQ(w->qos.reliability, Reliability::kBestEffort);
  EXPECT_EQ(w->qos.durability, Durability::kVolatile);
  EXPECT_EQ(w->vendor, to_string(pr.writer));
  EXPECT_FALSE(r->is_writer);
  EXPECT_EQ(r->type_name, "dvpf_msgs::VelocityCommand");
  EXPECT_EQ(r->qos.reliability, Reliability::kReliable);
  EXPECT_EQ(r->qos.deadline, Duration(200ms));
  EXPECT_EQ(r->vendor, to_string(pr.writer));
  EXPECT_EQ(w->participant_guid, r->participant_guid);
  EXPECT_NE(w->guid, r->guid);
  EXPECT_FALSE(qos_compatible(w->qos, r->qos));  // best effort offered, reliable requested
}

INSTANTIATE_TEST_SUITE_P(
    Vendors, RawTest,
    ::testing::Values(Pair{Vendor::kCycloneDds, Vendor::kFastDds, "cyclone_to_fastdds"},
                      Pair{Vendor::kFastDds, Vendor::kCycloneDds, "fastdds_to_cyclone"},
                      Pair{Vendor::kCycloneDds, Vendor::kCycloneDds, "cyclone_only"},
                      Pair{Vendor::kFastDds, Vendor::kFastDds, "fastdds_only"}),
    [](const auto& tp) { return std::string(tp.param.name); });

}  // namespace
}  // namespace dvpf::transport
