// Replay as a regression harness for the belief tracker: a short closed-loop flight
// (dvpf_vehicle_link + dvpf_belief_tracker + dvpf_planner in expert/circle mode, a transition
// model published latched by this test) is recorded with `dvpf_bag record` (pose, cmd_vel, the
// transition model, the tracker's estimate); then ONLY the pose, cmd_vel and transition model
// of the bag are played (`dvpf_bag play`) into a FRESH dvpf_belief_tracker on a fresh leased
// domain, and its estimates are compared with the recorded ones, matched by header stamp (the
// tracker stamps an estimate with the pose it corrected with).
//
// How the replay lines up with the flight: the tracker steps every model dt (62.5 ms) of pose
// time from the first pose it takes, so the replay starts (`--start-offset`) at the pose of a
// recorded estimate E that lies on the flight's step grid (chosen from the bag, see "E:"
// below): both trackers then step on the same poses. The model is played first on its own (the
// fresh tracker has wait_for_model: true and reports "in use"), so the first replayed pose is
// the fresh tracker's first; when DDS drops it (a reader that has not yet discovered the
// player's new writer), the attempt is discarded and repeated on another fresh tracker and
// domain (at most 3; measured: before the retry existed 1 of 5 runs lost it; since, 5 of 5
// runs needed one attempt).
//
// How close it is, and why not exact (measured on the loaded 2-core host, load 5-7, over 10
// runs; see the [measured] lines): every recorded estimate from E is matched by stamp
// (133-142 of 133-142); the median distance is 0 m: from 2-3 s after E on the replayed
// estimates are BIT-IDENTICAL to the recorded ones (the dvpf_core filter is deterministic
// given the same inputs in the same order), and the offline run of dvpf_core's tracker on the
// bag gives the same numbers. Before that they differ, so the harness bounds rather than
// asserts equality:
//   - the fresh tracker starts from a belief reset at E's pose, the flight's tracker from its
//     filtered belief: the first estimate differs by 0.07-0.08 m, the difference decays
//     (below 1 mm 1 s after E, 0 after 2-3 s);
//   - the tracker predicts with the LAST command it received: in the flight, in the order in
//     which pose and command samples reached the tracker; in the replay, the order in which
//     they reached the recorder (its receive timestamps). A command that the planner computed
//     from pose k and that reached the tracker after pose k+1 in the flight but before it at
//     the recorder (or the reverse) makes one step predict with another command;
//   - a pose the recorder lost (best effort) and the flight's tracker used as a step (or the
//     reverse) moves that step to the next pose, and the following beliefs differ slightly.
// The bound (median < kMedianM, settled max < kSettledMaxM) is checked against two controls
// computed offline from the same bag with dvpf_core's BeliefTracker: the flight's model (must
// agree, as the replay does) and the nominal model the tracker uses without one (a wrong model
// / no model replayed): it must FAIL the bound, so the bound can tell a wrong replay from a
// right one. Runtime about 20 s (a 9.5 s flight, its replay at rate 1).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <limits>
#include <map>
#include <mutex>
#include <regex>
#include <vector>

#include <gtest/gtest.h>

#include "dvpf/bag/bag_reader.hpp"
#include "dvpf/core/belief_tracker.hpp"
#include "dvpf/core/nominal_model.hpp"
#include "dvpf/io/config.hpp"
#include "dvpf/msg/cdr.hpp"
#include "dvpf/msg_codec/conversions.hpp"
#include "dvpf/testing/node_process.hpp"
#include "dvpf/transport/domain_lease.hpp"
#include "dvpf/transport/factory.hpp"
#include "dvpf/transport/topics.hpp"

namespace dvpf {
namespace {

using namespace std::chrono_literals;
using testing::NodeGroup;
using testing::NodeProcess;
using testing::wait_until;
namespace fs = std::filesystem;

constexpr const char* kExpertYaml =
    "expert: {center_m: [0.0, 0.0, 1.0], radius_m: 0.8, speed_mps: 1.0, laps: 1,"
    " land_at_end: false}\n";
// The flight's transition model: nominal with this move probability (the tracker's own
// nominal model, used without a model, has 0.6: the wrong-model control).
constexpr double kFlightMoveProbability = 0.95;
constexpr double kTrackerDefaultMoveProbability = 0.6;
constexpr std::size_t kFlightEstimates = 150;  // about 9.4 s of 16 Hz estimates
// The bound on the distance between replayed and recorded estimate positions: the median
// (measured: 0, bit-identical), the max once the initial belief has decayed (after
// kWarmUpNs; measured 7e-8 to 9.6e-4 m) and the max over all (measured 0.07-0.08 m, the first
// step after E). The
// settled max allows a few steps predicted with another command or corrected with another
// pose (a sample order or a loss that differs under load, see above): far below a cell
// (0.15 m) and the wrong model's differences (median 0.045 m).
constexpr double kMedianM = 1e-6;
constexpr double kSettledMaxM = 0.02;
constexpr double kMaxM = 0.15;

struct Estimates {
  std::mutex mutex;
  std::map<std::int64_t, msg::Odometry> by_stamp;
  std::size_t count() {
    std::lock_guard l(mutex);
    return by_stamp.size();
  }
  std::int64_t last_stamp() {
    std::lock_guard l(mutex);
    return by_stamp.empty() ? 0 : by_stamp.rbegin()->first;
  }
};

struct Listener {
  std::unique_ptr<transport::Participant> participant;
  std::unique_ptr<transport::Subscriber<msg::Odometry>> sub;
  Estimates estimates;
  explicit Listener(int domain) {
    participant = transport::make_participant(
        transport::ParticipantOptions{transport::Vendor::kCycloneDds, domain, "replay_test"});
    transport::SubscriberOptions<msg::Odometry> o;
    o.on_message = [this](const msg::Odometry& m) {
      std::lock_guard l(estimates.mutex);
      estimates.by_stamp[m.header.stamp_ns] = m;
    };
    sub = participant->create_subscriber<msg::Odometry>(topics::kEstimate, topics::pose_qos(), o);
  }
  ~Listener() {
    sub.reset();
    participant.reset();
  }
};

struct Diff {
  std::size_t matched = 0;
  std::size_t identical = 0;  ///< bit-identical positions
  double median_m = 0.0, max_m = 0.0;
  double settled_max_m = 0.0;     ///< max from E + kWarmUpNs on
  double identical_from_s = 0.0;  ///< s after E of the last matched estimate that differs
};

// The first estimates after E differ by the initial belief (see the file comment).
constexpr std::int64_t kWarmUpNs = 1'000'000'000;

// Distances between `a` and the recorded estimates at the same stamps within [from, to].
Diff compare(const std::map<std::int64_t, core::State4>& a,
             const std::map<std::int64_t, msg::Odometry>& recorded, std::int64_t from,
             std::int64_t to) {
  std::vector<double> d;
  Diff out;
  std::int64_t last_different = from;
  for (const auto& [stamp, s] : a) {
    if (stamp < from || stamp > to) continue;
    const auto it = recorded.find(stamp);
    if (it == recorded.end()) continue;
    const msg::Odometry& r = it->second;
    const double dist =
        std::sqrt((s[0] - r.x_m) * (s[0] - r.x_m) + (s[1] - r.y_m) * (s[1] - r.y_m) +
                  (s[2] - r.z_m) * (s[2] - r.z_m));
    d.push_back(dist);
    if (dist == 0.0) {
      ++out.identical;
    } else {
      last_different = stamp;
    }
    if (stamp >= from + kWarmUpNs) out.settled_max_m = std::max(out.settled_max_m, dist);
  }
  out.matched = d.size();
  out.identical_from_s = static_cast<double>(last_different - from) * 1e-9;
  if (d.empty()) return out;
  std::sort(d.begin(), d.end());
  out.median_m = d[d.size() / 2];
  out.max_m = d.back();
  return out;
}

std::string describe(const char* what, const Diff& d) {
  char buf[512];
  std::snprintf(buf, sizeof(buf),
                "[measured] %s: %zu matched estimates, %zu bit-identical, median %.3g m, max "
                "%.3g m, max after the first %.0f s %.3g m, last difference at +%.3f s",
                what, d.matched, d.identical, d.median_m, d.max_m, kWarmUpNs * 1e-9,
                d.settled_max_m, d.identical_from_s);
  return buf;
}

class BeliefReplayTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("dvpf_belief_replay_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    nodes_.tear_down(HasFailure());
    if (!HasFailure()) fs::remove_all(dir_);
  }
  NodeProcess& start(const std::string& name, std::vector<std::string> args) {
    return nodes_.start(name, args, dir_ / (name + ".log"));
  }
  NodeProcess& start_node(const std::string& name, const std::string& exe, int domain,
                          const std::string& yaml) {
    const fs::path params = dir_ / (name + ".yaml");
    std::ofstream(params) << "node_name: " << name << "\nheartbeat_hz: 5.0\n" << yaml;
    return start(name, {exe, "--dds", "cyclonedds", "--domain-id", std::to_string(domain),
                        "--params", params.string()});
  }
  // Runs `dvpf_bag play` to its end; true when it exits 0.
  bool play(const std::string& name, int domain, const std::vector<std::string>& extra) {
    std::vector<std::string> args{
        DVPF_BAG_EXE, "play",        bag_.string(),          "--dds",
        "cyclonedds", "--domain-id", std::to_string(domain), "--wait-for-readers-s",
        "30"};
    args.insert(args.end(), extra.begin(), extra.end());
    NodeProcess& p = start(name, args);
    if (!wait_until([&] { return !p.alive(); }, 90s)) return false;
    return p.stop(1s) == 0;
  }
  fs::path dir_;
  fs::path bag_;
  NodeGroup nodes_;
};

// Tests that a fresh belief tracker fed the recorded pose, cmd_vel and transition model of a
// closed-loop flight reproduces the recorded estimates within the bound, and that a tracker
// with the wrong (nominal) model would not.
TEST_F(BeliefReplayTest, FreshTrackerReproducesRecordedEstimates) {
  const core::LatticeSpec lattice = io::default_lattice_spec();
  const double dt_s = io::DvpfConfig{}.dt_s;
  const msg::TransitionModel model_msg =
      msg_codec::to_msg(core::nominal_dynamics_model(lattice, dt_s, kFlightMoveProbability), 7);

  // ---- 1. The flight, recorded.
  bag_ = dir_ / "flight";
  {
    transport::DomainLease lease;
    const int domain = lease.id();
    NodeProcess& recorder =
        start("recorder", {DVPF_BAG_EXE, "record", "-o", bag_.string(), "--dds", "cyclonedds",
                           "--domain-id", std::to_string(domain), topics::kPose,
                           topics::kVelocityCommand, topics::kTransitionModel, topics::kEstimate});
    Listener flight(domain);
    auto model_pub = flight.participant->create_publisher<msg::TransitionModel>(
        topics::kTransitionModel, topics::model_qos());
    ASSERT_TRUE(model_pub->publish(model_msg));  // latched: the tracker and recorder get it
    const fs::path link_params = dir_ / "vehicle_link.yaml";
    std::ofstream(link_params) << "node_name: vehicle_link\nmocap: {dropout_probability: 0.0}\n"
                                  "heartbeat_hz: 5\nrates: {status_hz: 10}\n";
    start("vehicle_link", {DVPF_VEHICLE_LINK_EXE, "--dds", "cyclonedds", "--domain-id",
                           std::to_string(domain), "--params", link_params.string()});
    NodeProcess& tracker =
        start_node("belief_tracker", DVPF_BELIEF_TRACKER_EXE, domain, "wait_for_model: true\n");
    start_node("planner", DVPF_PLANNER_EXE, domain,
               std::string("mode: expert\ninput: pose\n") + kExpertYaml);
    ASSERT_TRUE(wait_until([&] { return flight.estimates.count() >= kFlightEstimates; }, 60s))
        << "the flight gave " << flight.estimates.count() << " estimates";
    EXPECT_NE(tracker.log().find("transition model version 7 in use"), std::string::npos);
    for (auto it = nodes_.rbegin(); it != nodes_.rend(); ++it) {
      EXPECT_EQ((*it)->stop(15s), 0) << (*it)->name() << " did not stop cleanly";
    }
    ASSERT_FALSE(recorder.alive());
    nodes_.clear();
  }

  // ---- 2. What the bag holds: estimates by stamp, the pose stream and its receive times.
  std::map<std::int64_t, msg::Odometry> recorded;
  std::vector<bag::BagMessage> stream;  // poses and commands in bag (receive) order
  std::int64_t bag_start_ns = 0;
  std::size_t models = 0;
  {
    bag::BagReader reader(bag_);
    bag_start_ns = reader.metadata().starting_time_ns;
    bag::BagMessage m;
    while (reader.next(m)) {
      if (m.topic == topics::kEstimate) {
        const auto e = msg::cdr::decode<msg::Odometry>(m.data);
        recorded[e.header.stamp_ns] = e;
      } else if (m.topic == topics::kTransitionModel) {
        ++models;
      } else {
        stream.push_back(m);
      }
    }
  }
  ASSERT_EQ(models, 1U) << "the latched model was not recorded";
  ASSERT_GT(recorded.size(), 100U);
  // E: the estimate closest to its step-grid point, 1 to 3 s into the recording. The flight's
  // tracker steps at grid points g0 + k dt and stamps each estimate with the first pose at or
  // after its grid point; the fresh tracker's grid starts AT E's pose, so it lines up when E's
  // pose was (nearly) on the grid. Each recorded estimate n bounds g0: the pose before it
  // < g0 + k_n dt <= its pose. E is the estimate with the smallest upper bound; its distance
  // to the grid is at most that minus the largest lower bound ("grid error" below).
  std::map<std::int64_t, std::int64_t> pose_receive;  // pose stamp -> receive timestamp
  for (const bag::BagMessage& m : stream) {
    if (m.topic == topics::kPose) {
      pose_receive.emplace(msg::cdr::decode<msg::PoseStamped>(m.data).header.stamp_ns,
                           m.timestamp_ns);
    }
  }
  const std::int64_t first_estimate = recorded.begin()->first;
  constexpr std::int64_t kDtNs = 62'500'000;
  std::int64_t max_lower = std::numeric_limits<std::int64_t>::min();
  std::int64_t e_stamp = 0, e_upper = std::numeric_limits<std::int64_t>::max();
  for (const auto& [stamp, est] : recorded) {
    const auto it = pose_receive.find(stamp);
    if (it == pose_receive.end() || it == pose_receive.begin()) continue;
    const std::int64_t k = (stamp - first_estimate + kDtNs / 2) / kDtNs;
    max_lower = std::max(max_lower, std::prev(it)->first - k * kDtNs);
    const std::int64_t upper = stamp - k * kDtNs;
    if (stamp >= first_estimate + 1'000'000'000 && stamp <= first_estimate + 3'000'000'000 &&
        upper < e_upper) {
      e_upper = upper;
      e_stamp = stamp;
    }
  }
  ASSERT_NE(e_stamp, 0) << "no recorded estimate whose pose is in the bag";
  const std::int64_t e_receive = pose_receive.at(e_stamp);
  const double grid_error_ms = static_cast<double>(e_upper - max_lower) * 1e-6;
  // Start 0.5 ms before E's pose was received: E's pose is the first pose played.
  const std::int64_t offset_ns = e_receive - bag_start_ns - 500'000;
  const std::int64_t last_recorded = recorded.rbegin()->first;

  // ---- 3. Offline controls on the same stream (dvpf_core's tracker, bag order from E).
  const auto offline = [&](const core::DynamicsModel& model) {
    core::BeliefTracker t(model, core::BeliefTracker::Options{});
    std::map<std::int64_t, core::State4> out;
    for (const bag::BagMessage& m : stream) {
      if (m.timestamp_ns - bag_start_ns < offset_ns) continue;
      if (m.topic == topics::kPose) {
        const auto p = msg::cdr::decode<msg::PoseStamped>(m.data);
        if (t.on_pose(p.header.stamp_ns, msg_codec::to_state(p))) out[p.header.stamp_ns] = t.mean();
      } else {
        const auto c = msg::cdr::decode<msg::VelocityCommand>(m.data);
        t.on_command(c.header.stamp_ns, msg_codec::to_velocity(c));
      }
    }
    return out;
  };
  const Diff right =
      compare(offline(msg_codec::to_dynamics_model(model_msg)), recorded, e_stamp, last_recorded);
  const Diff wrong =
      compare(offline(msg_codec::to_dynamics_model(msg_codec::to_msg(
                  core::nominal_dynamics_model(lattice, dt_s, kTrackerDefaultMoveProbability), 1))),
              recorded, e_stamp, last_recorded);

  // ---- 4. The replay into a fresh tracker on a fresh domain. The first replayed pose can be
  // lost (a reader that has not yet discovered the player's new writer drops its sample): the
  // fresh tracker then starts one pose late, on another grid. That attempt is discarded and
  // the replay repeated with another fresh tracker on another fresh domain (3 attempts).
  std::map<std::int64_t, core::State4> replayed;
  int attempts = 0;
  for (; attempts < 3 && (replayed.empty() || replayed.begin()->first != e_stamp); ++attempts) {
    if (!replayed.empty()) {
      std::cout << "[measured] replay attempt " << attempts << ": the fresh tracker started at "
                << replayed.begin()->first << ", not at E " << e_stamp
                << " (first pose lost); again\n";
    }
    replayed.clear();
    transport::DomainLease lease;
    const int domain = lease.id();
    Listener replay(domain);
    const std::string name = "fresh_tracker_" + std::to_string(attempts);
    NodeProcess& tracker =
        start_node(name, DVPF_BELIEF_TRACKER_EXE, domain, "wait_for_model: true\n");
    ASSERT_TRUE(replay.sub->wait_for_publishers(1, 30s)) << "the fresh tracker did not appear";
    ASSERT_TRUE(play("play_model_" + std::to_string(attempts), domain,
                     {"--topics", topics::kTransitionModel}));
    ASSERT_TRUE(wait_until(
        [&] {
          return tracker.log().find("transition model version 7 in use") != std::string::npos;
        },
        30s))
        << "the fresh tracker did not take the played model";
    char offset[64];
    std::snprintf(offset, sizeof(offset), "%.9f", static_cast<double>(offset_ns) * 1e-9);
    ASSERT_TRUE(
        play("play_stream_" + std::to_string(attempts), domain,
             {"--topics", topics::kPose, topics::kVelocityCommand, "--start-offset", offset}));
    // The last samples may still be in flight when play exits.
    wait_until([&] { return replay.estimates.last_stamp() >= last_recorded; }, 10s);
    EXPECT_EQ(tracker.stop(15s), 0);
    std::lock_guard l(replay.estimates.mutex);
    for (const auto& [stamp, o] : replay.estimates.by_stamp) {
      replayed[stamp] = core::State4(o.x_m, o.y_m, o.z_m, o.yaw_rad);
    }
  }
  ASSERT_FALSE(replayed.empty());
  ASSERT_EQ(replayed.begin()->first, e_stamp)
      << "the fresh tracker did not start at E's pose in " << attempts << " attempts";
  const Diff replay = compare(replayed, recorded, e_stamp, last_recorded);
  std::size_t expected = 0;
  for (const auto& [stamp, est] : recorded) expected += stamp >= e_stamp ? 1 : 0;

  std::cout << "[measured] flight: " << recorded.size() << " recorded estimates, " << stream.size()
            << " poses + commands; replay from E = estimate at +"
            << static_cast<double>(e_stamp - first_estimate) * 1e-9 << " s (offset "
            << static_cast<double>(offset_ns) * 1e-9 << " s, grid error <= " << grid_error_ms
            << " ms), " << expected << " recorded estimates from E, " << replayed.size()
            << " replayed, " << attempts << " replay attempt(s)\n"
            << describe("DDS replay into a fresh tracker vs recorded", replay) << "\n"
            << describe("offline, the flight's model, bag order vs recorded", right) << "\n"
            << describe("offline, the wrong (nominal 0.6) model vs recorded", wrong) << "\n";
  // Most of the recorded estimates from E are reproduced at the same stamps.
  EXPECT_GE(replay.matched * 10, expected * 9) << "fewer than 90 % matched by stamp";
  EXPECT_LT(replay.median_m, kMedianM);
  EXPECT_LT(replay.settled_max_m, kSettledMaxM);
  EXPECT_LT(replay.max_m, kMaxM);
  // The controls: the flight's model agrees; the wrong one fails the bound (median and settled
  // max), so the bound tells a wrong replay from a right one.
  EXPECT_LT(right.median_m, kMedianM);
  EXPECT_LT(right.settled_max_m, kSettledMaxM);
  EXPECT_GE(wrong.matched * 10, expected * 9);
  EXPECT_GT(wrong.median_m, 100 * kMedianM) << "the bound cannot tell the wrong model";
  EXPECT_GT(wrong.settled_max_m, kSettledMaxM) << "the bound cannot tell the wrong model";
}

}  // namespace
}  // namespace dvpf
