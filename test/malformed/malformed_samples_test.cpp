// Malformed samples on the wire: the running loop (vehicle link with camera, perception,
// belief tracker, planner on beliefs) gets corrupted samples on every input from a rogue
// participant of the same domain, once with Cyclone DDS and once with Fast DDS on the rogue
// side: NaN, Inf and 1e30 in every float field, sequences whose lengths disagree, beliefs
// outside their lattice, wrong lattice sizes, stamps far in the future. Every node must stay
// up, count what it rejected (heartbeat or status), keep serving the valid traffic, and no
// command may come from a bad sample: the planner's commands carry the stamp of the belief
// (and so of the pose) they came from, and every injected sample has a stamp of its own.
//
// (The planner flies the expert here, which takes no policy field; bad policy fields are covered
// by the planner's own tests and the fuzz targets.)
// Then byte-level corruption on the wire (raw writers: no encoder on the way): random bytes,
// a valid encapsulation header with a random body, truncated samples, single bit flips and
// every 4-byte word of a valid sample replaced by 0x7fffffff (lying sequence and string
// lengths), on every input topic. Such bytes are mostly dropped by the vendor's decoder before a
// node sees them (the vendor fuzz targets, ./dvpf fuzz cyclone_msg | fastdds_msg, run the same
// decoding with sanitizers); what decodes is validated. Every node must stay up and keep
// serving. (A random body can decode into a well-formed command the vehicle then flies for a
// moment: the bus is open to any participant without DDS Security, docs/ARCHITECTURE.md.)
#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <map>
#include <mutex>
#include <random>
#include <regex>
#include <set>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "dvpf/msg/cdr.hpp"
#include "dvpf/testing/node_process.hpp"
#include "dvpf/testing/temp_dir.hpp"
#include "dvpf/transport/domain_lease.hpp"
#include "dvpf/transport/factory.hpp"
#include "dvpf/transport/raw.hpp"
#include "dvpf/transport/topics.hpp"

namespace dvpf {
namespace {

using namespace std::chrono_literals;
using testing::Clock;
using testing::NodeGroup;
using testing::NodeProcess;
using testing::wait_until;

std::int64_t wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

const double kNan = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();
constexpr double kHuge = 1e30;
// The default planning lattice (dvpf_io defaults): 34 x 34 x 21 x 16 over 5 x 5 x 2 m.
const msg::LatticeSpec kLattice{-2.5, 2.5, 34, -2.5, 2.5, 34, 0.0, 2.0, 21, 16};

// Corrupted byte strings from one valid serialized sample (seeded: the same every run).
std::vector<std::vector<std::uint8_t>> corrupted(const std::vector<std::uint8_t>& valid,
                                                 std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<std::vector<std::uint8_t>> out;
  const auto random_bytes = [&](std::size_t n) {
    std::vector<std::uint8_t> b(n);
    for (auto& x : b) x = static_cast<std::uint8_t>(rng());
    return b;
  };
  for (std::size_t n : {1U, 3U, 4U, 7U, 16U, 64U, 200U}) out.push_back(random_bytes(n));
  for (std::size_t n : {1U, 8U, 24U, 64U, 256U}) {  // a valid header, a random body
    auto b = random_bytes(n + 4);
    std::copy_n(valid.begin(), 4, b.begin());
    out.push_back(b);
  }
  for (std::size_t n = 4; n + 1 < valid.size(); n += std::max<std::size_t>(1, valid.size() / 12)) {
    out.emplace_back(valid.begin(), valid.begin() + static_cast<std::ptrdiff_t>(n));  // truncated
  }
  for (int i = 0; i < 24; ++i) {  // one bit flipped
    auto b = valid;
    const std::size_t bit = rng() % (b.size() * 8);
    b[bit / 8] = static_cast<std::uint8_t>(b[bit / 8] ^ (1U << (bit % 8)));
    out.push_back(b);
  }
  for (std::size_t at = 4; at + 4 <= valid.size() && at < 4 + 4 * 40; at += 4) {
    auto b = valid;  // a lying length wherever the word is one
    const std::uint32_t lie = 0x7fffffffU;
    std::memcpy(b.data() + at, &lie, 4);
    out.push_back(b);
  }
  return out;
}

class MalformedSamplesTest : public ::testing::TestWithParam<transport::Vendor> {
 protected:
  void SetUp() override {
    dir_ = tmp_.path();
    const auto vl = dir_ / "vehicle_link.yaml";
    std::ofstream(vl) << "node_name: vehicle_link\nmocap: {dropout_probability: 0.0}\n"
                         "heartbeat_hz: 5\nrates: {status_hz: 10, camera_hz: 2}\n"
                         "camera: {width_px: 80, height_px: 60}\n"
                         "failsafe: {hold_after_s: 0.5, land_after_s: 600.0}\n";
    start("vehicle_link", DVPF_VEHICLE_LINK_EXE, vl);
    start("belief_tracker", DVPF_BELIEF_TRACKER_EXE, params("belief_tracker", ""));
    start("perception", DVPF_PERCEPTION_EXE, params("perception", ""));
    start("planner", DVPF_PLANNER_EXE,
          params("planner",
                 "mode: expert\ninput: belief\nexpert: {center_m: [0.0, 0.0, 1.0], radius_m: 0.6,"
                 " speed_mps: 0.5, laps: 100, land_at_end: false}\n"));

    participant_ = transport::make_participant({GetParam(), lease_.id(), "rogue"});
    transport::SubscriberOptions<msg::VelocityCommand> co;
    co.validate = false;  // see everything that is on the wire
    co.on_message = [this](const msg::VelocityCommand& m) {
      std::lock_guard lock(mutex_);
      commands_.push_back(m);
    };
    commands_sub_ = participant_->create_subscriber<msg::VelocityCommand>(
        topics::kVelocityCommand, topics::command_qos(), co);
    transport::SubscriberOptions<msg::SparseBelief> bo;
    bo.validate = false;
    bo.on_message = [this](const msg::SparseBelief& m) {
      std::lock_guard lock(mutex_);
      belief_stamps_.push_back(m.header.stamp_ns);
      last_pose_stamp_ns_ = std::max(last_pose_stamp_ns_, m.header.stamp_ns);
    };
    beliefs_sub_ =
        participant_->create_subscriber<msg::SparseBelief>(topics::kBelief, topics::pose_qos(), bo);
    transport::SubscriberOptions<msg::Heartbeat> ho;
    ho.on_message = [this](const msg::Heartbeat& m) {
      std::lock_guard lock(mutex_);
      heartbeats_[m.node_name] = m;
    };
    heartbeats_sub_ = participant_->create_subscriber<msg::Heartbeat>(topics::kHeartbeat,
                                                                      topics::heartbeat_qos(), ho);
    transport::SubscriberOptions<msg::VehicleStatus> so;
    so.on_message = [this](const msg::VehicleStatus& m) {
      std::lock_guard lock(mutex_);
      status_ = m;
    };
    status_sub_ = participant_->create_subscriber<msg::VehicleStatus>(topics::kVehicleStatus,
                                                                      topics::status_qos(), so);
    // The rogue's writers: no validation on the way out.
    pose_pub_ = participant_->create_publisher<msg::PoseStamped>(topics::kPose, topics::pose_qos());
    cmd_pub_ = participant_->create_publisher<msg::VelocityCommand>(topics::kVelocityCommand,
                                                                    topics::command_qos());
    belief_pub_ =
        participant_->create_publisher<msg::SparseBelief>(topics::kBelief, topics::pose_qos());
    cloud_pub_ =
        participant_->create_publisher<msg::PointCloud>(topics::kCameraCloud, topics::cloud_qos());
    model_pub_ = participant_->create_publisher<msg::TransitionModel>(topics::kTransitionModel,
                                                                      topics::model_qos());
  }

  void TearDown() override {
    commands_sub_.reset();
    beliefs_sub_.reset();
    heartbeats_sub_.reset();
    status_sub_.reset();
    pose_pub_.reset();
    cmd_pub_.reset();
    belief_pub_.reset();
    cloud_pub_.reset();
    model_pub_.reset();
    participant_.reset();
    nodes_.tear_down(HasFailure());
    if (HasFailure()) tmp_.keep();  // the logs stay for the reader
  }

  std::filesystem::path params(const std::string& name, const std::string& yaml) {
    const auto p = dir_ / (name + ".yaml");
    std::ofstream(p) << "node_name: " << name << "\nheartbeat_hz: 5.0\n" << yaml;
    return p;
  }
  void start(const std::string& name, const std::string& exe, const std::filesystem::path& p) {
    nodes_.start(name,
                 std::vector<std::string>{exe, "--dds", "cyclonedds", "--domain-id",
                                          lease_.id_string(), "--params", p.string()},
                 dir_ / (name + ".log"));
  }
  std::size_t command_count() {
    std::lock_guard lock(mutex_);
    return commands_.size();
  }
  // Every node alive, and 30 more commands and beliefs come within 20 s each.
  void expect_still_serving(const std::string& after) {
    const std::size_t commands0 = command_count();
    const auto beliefs = [&] {
      std::lock_guard lock(mutex_);
      return belief_stamps_.size();
    };
    const std::size_t beliefs0 = beliefs();
    EXPECT_TRUE(wait_until([&] { return command_count() > commands0 + 30; }, 20s))
        << "commands stopped after " << after;
    EXPECT_TRUE(wait_until([&] { return beliefs() > beliefs0 + 30; }, 20s))
        << "beliefs stopped after " << after;
    for (auto& n : nodes_) EXPECT_TRUE(n->alive()) << n->name() << " died";
  }

  std::string heartbeat(const std::string& node) {
    std::lock_guard lock(mutex_);
    const auto it = heartbeats_.find(node);
    return it == heartbeats_.end() ? std::string() : it->second.detail;
  }
  // The number after `label` in the node's last heartbeat detail, -1 when absent.
  long counter(const std::string& node, const std::string& label) {
    std::smatch m;
    const std::string d = heartbeat(node);
    if (!std::regex_search(d, m, std::regex(label + " (\\d+)"))) return -1;
    return std::stol(m[1]);
  }
  // A stamp of its own for each injected sample: between two real poses (10 ms apart, the
  // real ones on a 10 ms grid), odd nanoseconds, never reused.
  std::int64_t bad_stamp(bool pose = false) {
    std::lock_guard lock(mutex_);
    const std::int64_t s = std::max(last_pose_stamp_ns_, next_bad_ns_) + 5'000'001;
    next_bad_ns_ = s + 2;
    bad_stamps_.insert(s);
    if (pose) bad_pose_stamps_.insert(s);
    return s;
  }

  transport::DomainLease lease_;  // first member: taken before the nodes start, given back last
  dvpf::testing::TempDir tmp_{"dvpf_malformed"};  // kept when the test fails
  std::filesystem::path dir_;
  NodeGroup nodes_;
  std::unique_ptr<transport::Participant> participant_;
  std::unique_ptr<transport::Subscriber<msg::VelocityCommand>> commands_sub_;
  std::unique_ptr<transport::Subscriber<msg::SparseBelief>> beliefs_sub_;
  std::unique_ptr<transport::Subscriber<msg::Heartbeat>> heartbeats_sub_;
  std::unique_ptr<transport::Subscriber<msg::VehicleStatus>> status_sub_;
  std::unique_ptr<transport::Publisher<msg::PoseStamped>> pose_pub_;
  std::unique_ptr<transport::Publisher<msg::VelocityCommand>> cmd_pub_;
  std::unique_ptr<transport::Publisher<msg::SparseBelief>> belief_pub_;
  std::unique_ptr<transport::Publisher<msg::PointCloud>> cloud_pub_;
  std::unique_ptr<transport::Publisher<msg::TransitionModel>> model_pub_;

  std::mutex mutex_;
  std::vector<msg::VelocityCommand> commands_;
  std::vector<std::int64_t> belief_stamps_;
  std::map<std::string, msg::Heartbeat> heartbeats_;
  msg::VehicleStatus status_;
  std::int64_t last_pose_stamp_ns_ = 0;
  std::int64_t next_bad_ns_ = 0;
  std::set<std::int64_t> bad_stamps_;
  std::set<std::int64_t> bad_pose_stamps_;  // a belief with one of these came from a bad pose
};

// Every float field of a pose, one at a time, set to each of NaN, +Inf, -Inf, 1e30.
std::vector<msg::PoseStamped> bad_poses(const std::function<std::int64_t()>& stamp) {
  std::vector<msg::PoseStamped> out;
  for (double v : {kNan, kInf, -kInf, kHuge, -kHuge}) {
    for (int f = 0; f < 6; ++f) {
      msg::PoseStamped p;
      p.header.stamp_ns = stamp();
      p.header.frame_id = "world";
      p.z_m = 1.0;
      double* fields[] = {&p.x_m, &p.y_m, &p.z_m, &p.roll_rad, &p.pitch_rad, &p.yaw_rad};
      *fields[f] = v;
      out.push_back(p);
    }
  }
  return out;
}

// A valid belief of the planning lattice, stamped `stamp_ns`.
msg::SparseBelief good_belief(std::int64_t stamp_ns) {
  msg::SparseBelief b;
  b.header.stamp_ns = stamp_ns;
  b.header.frame_id = "world";
  b.lattice = kLattice;
  b.indices = {1000, 1001};
  b.probabilities = {0.5, 0.5};
  b.mean_z_m = 1.0;
  return b;
}

std::vector<msg::SparseBelief> bad_beliefs(const std::function<std::int64_t()>& stamp) {
  std::vector<msg::SparseBelief> out;
  const auto good = [&] { return good_belief(stamp()); };
  {
    auto b = good();  // a sequence whose length disagrees with its partner
    b.probabilities = {1.0};
    out.push_back(b);
  }
  {
    auto b = good();  // a cell index outside the lattice
    b.indices = {1000, 34u * 34u * 21u * 16u};
    out.push_back(b);
  }
  {
    auto b = good();  // a lattice the planner does not plan on
    b.lattice.x_bins = 33;
    out.push_back(b);
  }
  {
    auto b = good();  // a lattice of absurd size
    b.lattice.x_bins = std::numeric_limits<std::int32_t>::max();
    out.push_back(b);
  }
  for (double v : {kNan, kInf, kHuge, -0.5}) {  // probabilities that are not a distribution
    auto b = good();
    b.probabilities = {v, 0.5};
    out.push_back(b);
  }
  for (double v : {kNan, kInf, kHuge}) {  // the mean
    auto b = good();
    b.mean_x_m = v;
    out.push_back(b);
    auto c = good();
    c.mean_yaw_rad = v;
    out.push_back(c);
  }
  {
    auto b = good();  // a stamp far in the future must not stop the stream behind it
    b.header.stamp_ns = std::numeric_limits<std::int64_t>::max() - 1;
    out.push_back(b);
  }
  return out;
}

TEST_P(MalformedSamplesTest, NodesRejectCountAndKeepServingAndNoBadSampleBecomesACommand) {
  // 1. The loop runs: beliefs and commands flow, every node is up.
  ASSERT_TRUE(commands_sub_->wait_for_publishers(1, 30s));
  ASSERT_TRUE(wait_until([&] { return command_count() > 50; }, 60s)) << "no commands";
  for (const char* n : {"vehicle_link", "belief_tracker", "perception", "planner"}) {
    ASSERT_TRUE(wait_until([&] { return !heartbeat(n).empty(); }, 30s)) << "no heartbeat: " << n;
  }
  ASSERT_TRUE(pose_pub_->wait_for_subscribers(1, 20s));    // the tracker
  ASSERT_TRUE(belief_pub_->wait_for_subscribers(2, 20s));  // planner, this test
  ASSERT_TRUE(cmd_pub_->wait_for_subscribers(2, 20s));     // vehicle link, tracker (+ this test)
  ASSERT_TRUE(cloud_pub_->wait_for_subscribers(1, 20s));
  ASSERT_TRUE(model_pub_->wait_for_subscribers(1, 20s));
  const long tracker_poses0 = counter("belief_tracker", "rejected poses");
  const long tracker_models0 = counter("belief_tracker", "models");
  const long planner_inputs0 = counter("planner", "rejected inputs");
  const long planner_gated0 = counter("planner", "gated inputs");
  const long clouds0 = counter("perception", "rejected");
  ASSERT_GE(tracker_poses0, 0) << heartbeat("belief_tracker");
  ASSERT_GE(planner_inputs0, 0) << heartbeat("planner");
  ASSERT_GE(planner_gated0, 0) << heartbeat("planner");
  ASSERT_GE(clouds0, 0) << heartbeat("perception");
  const std::uint32_t rejected_commands0 = [&] {
    std::lock_guard lock(mutex_);
    return status_.rejected_commands;
  }();

  // 2. Inject, paced like a sensor (the pacing is not a wait: nothing is waited for).
  const auto stamp = [this] { return bad_stamp(); };
  const auto pose_stamp = [this] { return bad_stamp(true); };
  const auto pace = [] { std::this_thread::sleep_for(3ms); };
  for (const auto& p : bad_poses(pose_stamp)) {
    pose_pub_->publish(p);
    pace();
  }
  {
    msg::PoseStamped future;  // a stamp far ahead must not lock the tracker out of real poses
    future.header.stamp_ns = std::numeric_limits<std::int64_t>::max() - 1;
    future.header.frame_id = "world";
    future.z_m = 1.0;
    pose_pub_->publish(future);
  }
  for (const auto& b : bad_beliefs(stamp)) {
    belief_pub_->publish(b);
    pace();
  }
  for (double v : {kNan, kInf, -kInf, kHuge}) {
    for (int f = 0; f < 4; ++f) {
      msg::VelocityCommand c;
      c.header.stamp_ns = stamp();
      double* fields[] = {&c.vx_mps, &c.vy_mps, &c.vz_mps, &c.yaw_rate_radps};
      *fields[f] = v;
      cmd_pub_->publish(c);
      pace();
    }
  }
  {
    msg::PointCloud c;  // lying lengths, NaN / 1e30 points
    c.header.stamp_ns = stamp();
    c.header.frame_id = "world";
    c.xyz_m = {0.1F, 0.2F};  // not a multiple of 3
    cloud_pub_->publish(c);
    c.xyz_m = {0.1F, 0.2F, 0.3F};
    c.rgb = {1, 2};  // neither empty nor 3 per point
    cloud_pub_->publish(c);
    c.rgb.clear();
    c.xyz_m = {std::numeric_limits<float>::quiet_NaN(), 0.0F, 1.0F, 1e30F, 0.0F, 1.0F};
    cloud_pub_->publish(c);
  }
  {
    msg::TransitionModel m;  // kernels that are not distributions, NaN, a wrong dt
    m.lattice = kLattice;
    m.dt_s = 0.0625;
    m.version = 990001;
    m.kernels.fill(kHuge);
    model_pub_->publish(m);
    m.version = 990002;
    m.kernels.fill(1.0 / 81.0);
    m.kernels[5] = kNan;
    model_pub_->publish(m);
    m.version = 990003;
    m.kernels.fill(1.0 / 81.0);
    m.dt_s = -1.0;
    model_pub_->publish(m);
  }

  // 3. Each node counted what it refused (heartbeats come at 5 Hz).
  EXPECT_TRUE(wait_until(
      [&] { return counter("belief_tracker", "rejected poses") >= tracker_poses0 + 20; }, 20s))
      << heartbeat("belief_tracker");
  EXPECT_TRUE(
      wait_until([&] { return counter("belief_tracker", "models") >= tracker_models0 + 1; }, 20s))
      << heartbeat("belief_tracker");
  EXPECT_TRUE(wait_until(
      [&] { return counter("planner", "rejected inputs") >= planner_inputs0 + 10; }, 20s))
      << heartbeat("planner");
  // The well-formed belief of another lattice and the one stamped near INT64_MAX pass
  // validation; the planner's input gate refuses them (not of the stream it follows).
  EXPECT_TRUE(
      wait_until([&] { return counter("planner", "gated inputs") >= planner_gated0 + 2; }, 20s))
      << heartbeat("planner");
  EXPECT_TRUE(wait_until([&] { return counter("perception", "rejected") >= clouds0 + 2; }, 20s))
      << heartbeat("perception");
  EXPECT_TRUE(wait_until(
      [&] {
        std::lock_guard lock(mutex_);
        return status_.rejected_commands >= rejected_commands0 + 4;
      },
      20s))
      << "the vehicle link did not count the bad commands";

  // 4. Valid traffic still served: new beliefs with real stamps and commands keep coming.
  expect_still_serving("the malformed samples (a future stamp locked the tracker out?)");

  // 5. No command and no belief came from an injected sample; every command is finite.
  {
    std::lock_guard lock(mutex_);
    for (const auto& c : commands_) {
      if (bad_stamps_.contains(c.header.stamp_ns)) {
        // A command the rogue itself sent is on the topic too: only the planner's count.
        const bool finite = std::isfinite(c.vx_mps) && std::isfinite(c.vy_mps) &&
                            std::isfinite(c.vz_mps) && std::isfinite(c.yaw_rate_radps);
        const bool huge = std::abs(c.vx_mps) >= kHuge || std::abs(c.vy_mps) >= kHuge ||
                          std::abs(c.vz_mps) >= kHuge || std::abs(c.yaw_rate_radps) >= kHuge;
        EXPECT_TRUE(!finite || huge) << "a command carries the stamp of an injected sample";
        continue;
      }
      EXPECT_TRUE(std::isfinite(c.vx_mps) && std::isfinite(c.vy_mps) && std::isfinite(c.vz_mps) &&
                  std::isfinite(c.yaw_rate_radps));
      EXPECT_LT(std::abs(c.header.stamp_ns - wall_ns()), 3'600'000'000'000)
          << "a command stamped " << c.header.stamp_ns;
    }
    for (std::int64_t s : belief_stamps_) {  // this test's own bad beliefs are seen here too
      EXPECT_FALSE(bad_pose_stamps_.contains(s))
          << "the tracker published a belief from a bad pose";
    }
  }
  std::cout << "[measured] after injection: tracker '" << heartbeat("belief_tracker")
            << "', planner '" << heartbeat("planner") << "', perception '"
            << heartbeat("perception") << "'\n";

  // 6. Byte-level corruption through raw writers on every input topic.
  {
    msg::PoseStamped pose;
    pose.header.stamp_ns = bad_stamp(true);
    pose.header.frame_id = "world";
    pose.z_m = 1.0;
    msg::VelocityCommand cmd;
    cmd.header.stamp_ns = bad_stamp();
    cmd.header.frame_id = "world";
    const msg::SparseBelief belief = good_belief(bad_stamp());
    msg::PointCloud cloud;
    cloud.header.stamp_ns = bad_stamp();
    cloud.header.frame_id = "world";
    cloud.xyz_m = {0.1F, 0.2F, 0.3F, 0.4F, 0.5F, 0.6F};
    cloud.rgb = {1, 2, 3, 4, 5, 6};
    msg::TransitionModel model;
    model.lattice = kLattice;
    model.dt_s = 0.0625;
    model.version = 990010;
    model.kernels.fill(1.0 / 81.0);
    struct Target {
      const char* topic;
      const char* type;
      transport::Qos qos;
      std::vector<std::uint8_t> valid;
    };
    const std::vector<Target> targets = {
        {topics::kPose, msg::MsgTraits<msg::PoseStamped>::name, topics::pose_qos(),
         msg::cdr::encode(pose)},
        {topics::kVelocityCommand, msg::MsgTraits<msg::VelocityCommand>::name,
         topics::command_qos(), msg::cdr::encode(cmd)},
        {topics::kBelief, msg::MsgTraits<msg::SparseBelief>::name, topics::pose_qos(),
         msg::cdr::encode(belief)},
        {topics::kCameraCloud, msg::MsgTraits<msg::PointCloud>::name, topics::cloud_qos(),
         msg::cdr::encode(cloud)},
        {topics::kTransitionModel, msg::MsgTraits<msg::TransitionModel>::name, topics::model_qos(),
         msg::cdr::encode(model)},
    };
    // A participant of its own: Fast DDS refuses raw access to a type used typed in the same
    // participant (the rogue's typed writers above).
    auto raw = transport::make_participant({GetParam(), lease_.id(), "rogue_raw"});
    std::vector<std::unique_ptr<transport::RawWriter>> writers;
    for (const auto& t : targets) {
      writers.push_back(raw->create_raw_writer(t.topic, t.type, t.qos));
    }
    for (std::size_t i = 0; i < targets.size(); ++i) {
      ASSERT_TRUE(wait_until([&] { return writers[i]->matched() >= 1; }, 20s))
          << "no reader matched the raw writer of " << targets[i].topic;
    }
    std::size_t written = 0;
    std::size_t refused = 0;
    for (std::size_t i = 0; i < targets.size(); ++i) {
      for (const auto& bytes : corrupted(targets[i].valid, 1000 + i)) {
        ++(writers[i]->write(bytes) ? written : refused);
        std::this_thread::sleep_for(1ms);  // pacing, as a sensor (nothing is waited for)
      }
    }
    for (auto& w : writers) (void)w->wait_for_acknowledgments(5s);
    std::cout << "[measured] raw corruption: " << written << " samples written, " << refused
              << " refused by the rogue's own middleware\n";
    EXPECT_GT(written, 100U);
  }
  expect_still_serving("the byte-level corruption");
  std::cout << "[measured] after raw corruption: tracker '" << heartbeat("belief_tracker")
            << "', planner '" << heartbeat("planner") << "', perception '"
            << heartbeat("perception") << "'\n";

  // 7. Clean exits.
  for (auto it = nodes_.rbegin(); it != nodes_.rend(); ++it) {
    EXPECT_EQ((*it)->stop(15s), 0) << (*it)->name() << " did not exit cleanly on SIGINT";
  }
}

INSTANTIATE_TEST_SUITE_P(RogueVendors, MalformedSamplesTest,
                         ::testing::Values(transport::Vendor::kCycloneDds,
                                           transport::Vendor::kFastDds),
                         [](const ::testing::TestParamInfo<transport::Vendor>& p) {
                           return std::string(transport::to_string(p.param));
                         });

}  // namespace
}  // namespace dvpf
