// Record and play over DDS, both vendors, on leased domain ids: every message type recorded
// from writers of both vendors and played back into readers of both (bytes identical), latched
// topics, play timing at rate 1 and 2 (inter-arrival error measured), the clock of a replay and
// a sim-time recording of it, a corrupt message skipped,
// unknown and changed types refused by name, and the kill -9 drill with the dvpf_bag
// executable (the bag opens, reindex works, at most 100 ms of a 100 Hz stream lost).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <mutex>
#include <numeric>
#include <regex>
#include <sstream>
#include <thread>

#include "dvpf/bag/bag_reader.hpp"
#include "dvpf/bag/bag_writer.hpp"
#include "dvpf/bag/error.hpp"
#include "dvpf/bag/player.hpp"
#include "dvpf/bag/recorder.hpp"
#include "dvpf/bag/type_registry.hpp"
#include "dvpf/msg/cdr.hpp"
#include "dvpf/node/node_clock.hpp"
#include "dvpf/testing/messages.hpp"
#include "dvpf/testing/node_process.hpp"
#include "dvpf/testing/temp_dir.hpp"
#include "dvpf/transport/domain_lease.hpp"
#include "dvpf/transport/factory.hpp"
#include "dvpf/transport/topics.hpp"

namespace dvpf::bag {
namespace {

namespace fs = std::filesystem;
namespace tr = dvpf::transport;
using namespace std::chrono_literals;
using testing::Clock;

using testing::NodeProcess;
using testing::wait_until;

/// Collects the raw samples of one reader as they arrive.
class Collector {
 public:
  Collector(tr::Participant& p, const std::string& topic, const std::string& type,
            const tr::Qos& qos) {
    reader_ = p.create_raw_reader(topic, type, qos, [this] { drain(true); });
    ready_.store(true);
    drain(false);
  }
  ~Collector() {
    {
      std::lock_guard g(drain_mutex_);  // a drain in progress finishes first
      ready_.store(false);
    }
    reader_.reset();
  }
  std::size_t size() {
    drain(false);
    std::lock_guard lock(mutex_);
    return samples_.size();
  }
  std::vector<tr::RawSample> samples() {
    drain(false);
    std::lock_guard lock(mutex_);
    return samples_;
  }
  int matched() const { return reader_->matched(); }

 private:
  // The middleware thread never waits for drain_mutex_ (Fast DDS calls back holding the
  // reader's lock, which take() on this thread needs).
  void drain(bool from_middleware) {
    std::unique_lock guard(drain_mutex_, std::defer_lock);
    if (from_middleware) {
      if (!guard.try_lock()) return;
    } else {
      guard.lock();
    }
    if (!ready_.load()) return;  // under drain_mutex_, where the destructor clears it
    while (auto s = reader_->take()) {
      std::lock_guard lock(mutex_);
      samples_.push_back(std::move(*s));
    }
  }
  std::unique_ptr<tr::RawReader> reader_;
  std::atomic<bool> ready_{false};
  std::mutex drain_mutex_, mutex_;
  std::vector<tr::RawSample> samples_;
};

/// Runs a shell command; its stdout and stderr.
std::string run_capture(const std::string& cmd) {
  std::string out;
  FILE* p = popen(("(" + cmd + ") 2>&1").c_str(), "r");
  if (!p) return out;
  char buf[4096];
  while (std::fgets(buf, sizeof(buf), p)) out += buf;
  pclose(p);
  return out;
}

// An empty folder `name` in this process's scratch folder (removed at exit).
fs::path fresh_dir(const std::string& name) {
  static const dvpf::testing::TempDir scratch("dvpf_bag_dds");
  const fs::path d = scratch / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

const char* vendor_name(tr::Vendor v) {
  return v == tr::Vendor::kCycloneDds ? "cyclone" : "fastdds";
}

// ---------------------------------------------------------------- every type, both vendors

struct VendorPair {
  tr::Vendor recorder;
  tr::Vendor player;
  const char* name;
};

class EveryTypeTest : public ::testing::TestWithParam<VendorPair> {
 protected:
  tr::DomainLease lease_;
};

// Tests that samples of every DVPF type from writers of both vendors are recorded in one run
// (the bag passes the independent layout check) and played back into readers of both vendors
// with the recorded bytes (identical bytes: Fast DDS writes them as they are; Cyclone writes
// them through the compiled type, which gives a Cyclone writer's bytes back exactly and a Fast
// DDS writer's up to alignment padding, which Fast DDS does not zero), decoding to what was
// sent.
TEST_P(EveryTypeTest, RecordedFromBothVendorsPlaysIntoBoth) {
  const VendorPair vp = GetParam();
  const fs::path root = fresh_dir(std::string("every_") + vp.name);
  const fs::path dir = root / "every";
  auto cyc = tr::make_participant({tr::Vendor::kCycloneDds, lease_.id(), "src_cyclone"});
  auto fdd = tr::make_participant({tr::Vendor::kFastDds, lease_.id(), "src_fastdds"});
  auto rec_p = tr::make_participant({vp.recorder, lease_.id(), "recorder"});
  struct Source {
    std::string topic, type;
    tr::Vendor vendor;
    std::vector<std::vector<std::uint8_t>> sent;  // codec bytes of the messages sent
    std::function<void()> publish;
    std::function<int()> matched;
    std::function<bool(const std::vector<std::uint8_t>&, std::size_t)> decodes_to_sent;
  };
  std::vector<Source> sources;
  std::vector<std::shared_ptr<void>> keep;
  const tr::Qos qos = tr::Qos::status(10);
  std::uint64_t seed = 1;
  const auto add = [&](auto tag, tr::Participant& p, tr::Vendor v) {
    using T = typename decltype(tag)::type;
    const std::string type = msg::MsgTraits<T>::name;
    Source s;
    s.topic = "dvpf/it/bag/" + type.substr(type.rfind(':') + 1) + "/" + vendor_name(v);
    s.type = type;
    s.vendor = v;
    std::shared_ptr<tr::Publisher<T>> pub = p.create_publisher<T>(s.topic, qos);
    keep.push_back(pub);
    auto msgs = std::make_shared<std::vector<T>>();
    for (int k = 0; k < 2; ++k) {
      msgs->push_back(msg::testing::random_message<T>(seed++, 3));
      s.sent.push_back(msg::cdr::encode(msgs->back()));
    }
    s.publish = [pub, msgs] {
      for (const T& m : *msgs) pub->publish(m);
    };
    s.matched = [pub] { return pub->matched_subscribers(); };
    s.decodes_to_sent = [msgs](const std::vector<std::uint8_t>& b, std::size_t k) {
      return msg::testing::first_difference((*msgs)[k], msg::cdr::decode<T>(b)).empty();
    };
    sources.push_back(std::move(s));
  };
#define DVPF_ADD_SOURCES(T)                                         \
  add(std::type_identity<msg::T>{}, *cyc, tr::Vendor::kCycloneDds); \
  add(std::type_identity<msg::T>{}, *fdd, tr::Vendor::kFastDds);
  DVPF_MSG_TOPIC_TYPES(DVPF_ADD_SOURCES)
#undef DVPF_ADD_SOURCES
  ASSERT_EQ(sources.size(), 2 * msg::kTopicTypeCount);

  RecorderOptions ro;
  ro.all = true;
  ro.exclude_regex = "^dvpf/heartbeat$";
  {
    Recorder rec(*rec_p, dir, ro);
    ASSERT_TRUE(wait_until(
        [&] {
          return std::all_of(sources.begin(), sources.end(),
                             [](const Source& s) { return s.matched() >= 1; });
        },
        60s))
        << "the recorder did not subscribe to every topic";
    for (auto& s : sources) s.publish();
    // Two messages per source: 2 vendors x every type x 2.
    ASSERT_TRUE(wait_until([&] { return rec.stats().received >= 4 * msg::kTopicTypeCount; }, 30s))
        << rec.stats().received;
    rec.stop();
    EXPECT_EQ(rec.stats().written, 4 * msg::kTopicTypeCount);
  }
  std::string args = " " + dir.string();
  for (const auto& s : sources) args += " --expect-topic " + s.topic + "=2";
  const int rc = std::system((std::string(DVPF_PYTHON) + " " + DVPF_CHECK_SCRIPT + args).c_str());
  EXPECT_EQ(rc, 0) << "the independent layout check failed";

  // The bag: every type, by ROS name, with the recorded bytes.
  BagReader reader(dir);
  std::map<std::string, std::vector<std::vector<std::uint8_t>>> recorded;
  {
    BagMessage m;
    while (reader.next(m)) recorded[m.topic].push_back(m.data);
  }
  for (const auto& s : sources) {
    ASSERT_EQ(recorded[s.topic].size(), 2U) << s.topic;
    EXPECT_EQ(reader.topics().at(s.topic).type, ros_type_name(s.type));
    for (std::size_t k = 0; k < 2; ++k) {
      EXPECT_TRUE(s.decodes_to_sent(recorded[s.topic][k], k)) << s.topic;
    }
  }

  // Play into readers of both vendors.
  auto play_p = tr::make_participant({vp.player, lease_.id(), "player"});
  // Raw readers on their own participants (Fast DDS keeps typed and raw use of a type apart).
  auto obs_cyc = tr::make_participant({tr::Vendor::kCycloneDds, lease_.id(), "obs_cyclone"});
  auto obs_fdd = tr::make_participant({tr::Vendor::kFastDds, lease_.id(), "obs_fastdds"});
  std::vector<std::unique_ptr<Collector>> cols;  // per source: cyclone, fastdds
  for (const auto& s : sources) {
    cols.push_back(std::make_unique<Collector>(*obs_cyc, s.topic, s.type, qos));
    cols.push_back(std::make_unique<Collector>(*obs_fdd, s.topic, s.type, qos));
  }
  PlayerOptions po;
  po.rate = 4.0;
  po.wait_for_readers_s = 0.0;
  Player player(*play_p, reader, po);
  ASSERT_TRUE(wait_until(
      [&] {
        return player.min_matched_readers() >= 2 &&
               std::all_of(cols.begin(), cols.end(), [](auto& c) { return c->matched() >= 1; });
      },
      60s))
      << "readers did not match the player";
  const PlayStats st = player.play();
  EXPECT_EQ(st.published, 4 * msg::kTopicTypeCount);
  EXPECT_EQ(st.corrupt_skipped, 0U);
  ASSERT_TRUE(wait_until(
      [&] { return std::all_of(cols.begin(), cols.end(), [](auto& c) { return c->size() >= 2; }); },
      30s));
  for (std::size_t i = 0; i < sources.size(); ++i) {
    const Source& s = sources[i];
    const bool identical = vp.player == tr::Vendor::kFastDds || s.vendor == tr::Vendor::kCycloneDds;
    for (std::size_t r = 0; r < 2; ++r) {
      const auto got = cols[2 * i + r]->samples();
      ASSERT_EQ(got.size(), 2U) << s.topic;
      for (std::size_t k = 0; k < 2; ++k) {
        EXPECT_TRUE(s.decodes_to_sent(got[k].bytes, k)) << s.topic << " reader " << r;
        if (identical) {
          EXPECT_EQ(got[k].bytes, recorded[s.topic][k]) << s.topic << " reader " << r;
        }
      }
    }
  }
  fs::remove_all(root);
}

INSTANTIATE_TEST_SUITE_P(Vendors, EveryTypeTest,
                         ::testing::Values(VendorPair{tr::Vendor::kCycloneDds, tr::Vendor::kFastDds,
                                                      "record_cyclone_play_fastdds"},
                                           VendorPair{tr::Vendor::kFastDds, tr::Vendor::kCycloneDds,
                                                      "record_fastdds_play_cyclone"}),
                         [](const auto& tp) { return std::string(tp.param.name); });

// ---------------------------------------------------------------- latched topics

class LatchedTest : public ::testing::TestWithParam<tr::Vendor> {
 protected:
  tr::DomainLease lease_;
};

// Tests that a latched (transient-local) sample published before the recorder started is
// recorded, and that play publishes it first (even with a start offset past it) so that a
// reader joining late gets it.
TEST_P(LatchedTest, LatchedSampleRecordedAndReplayedToALateReader) {
  const fs::path root = fresh_dir(std::string("latched_") + vendor_name(GetParam()));
  const fs::path dir = root / "latched";
  auto src = tr::make_participant({GetParam(), lease_.id(), "src"});
  auto model_pub =
      src->create_publisher<msg::TransitionModel>("dvpf/it/model", tr::Qos::latched_model());
  const auto model = msg::testing::random_message<msg::TransitionModel>(11, 5);
  ASSERT_TRUE(model_pub->publish(model));
  auto pose_pub = src->create_publisher<msg::PoseStamped>("dvpf/it/pose", tr::Qos::status(10));
  auto rec_p = tr::make_participant({tr::Vendor::kCycloneDds, lease_.id(), "recorder"});
  {
    RecorderOptions ro;
    ro.topics = {"dvpf/it/model", "dvpf/it/pose"};
    Recorder rec(*rec_p, dir, ro);
    ASSERT_TRUE(wait_until([&] { return pose_pub->matched_subscribers() >= 1; }, 30s));
    ASSERT_TRUE(wait_until([&] { return rec.stats().per_topic["dvpf/it/model"] >= 1; }, 30s))
        << "the latched sample was not recorded";
    for (int i = 0; i < 50; ++i) {  // 1 s of poses at 50 Hz
      pose_pub->publish(msg::testing::random_message<msg::PoseStamped>(100 + i));
      std::this_thread::sleep_for(20ms);  // the publishing rate of the recorded stream
    }
    ASSERT_TRUE(wait_until([&] { return rec.stats().per_topic["dvpf/it/pose"] >= 50; }, 30s));
  }
  BagReader reader(dir);
  ASSERT_TRUE(reader.topics().at("dvpf/it/model").latched());
  EXPECT_FALSE(reader.topics().at("dvpf/it/pose").latched());
  model_pub.reset();
  pose_pub.reset();

  auto play_p = tr::make_participant({GetParam(), lease_.id(), "player"});
  auto obs = tr::make_participant({tr::Vendor::kCycloneDds, lease_.id(), "observer"});
  Collector poses(*obs, "dvpf/it/pose", "dvpf_msgs::PoseStamped", tr::Qos::status(100));
  PlayerOptions po;
  po.start_offset_s = 0.3;
  po.wait_for_readers_s = 0.0;
  Player player(*play_p, reader, po);
  ASSERT_TRUE(wait_until([&] { return poses.matched() >= 1; }, 30s));
  PlayStats st;
  std::thread t([&] { st = player.play(); });
  // A reader of the model that joins while the poses play still gets the latched model.
  ASSERT_TRUE(wait_until([&] { return poses.size() >= 5; }, 30s));
  Collector late(*obs, "dvpf/it/model", "dvpf_msgs::TransitionModel", tr::Qos::latched_model());
  EXPECT_TRUE(wait_until([&] { return late.size() >= 1; }, 20s)) << "late reader got no model";
  t.join();
  ASSERT_GE(late.size(), 1U);
  EXPECT_TRUE(msg::testing::first_difference(
                  model, msg::cdr::decode<msg::TransitionModel>(late.samples()[0].bytes))
                  .empty());
  // All played (the first poses may reach the reader before its writer matched: not counted).
  EXPECT_GE(st.published, 1U + static_cast<std::uint64_t>(poses.size()));
  EXPECT_LT(poses.size(), 50U);  // the offset skipped the first poses
  fs::remove_all(root);
}

INSTANTIATE_TEST_SUITE_P(Vendors, LatchedTest,
                         ::testing::Values(tr::Vendor::kCycloneDds, tr::Vendor::kFastDds),
                         [](const auto& tp) { return std::string(vendor_name(tp.param)); });

// ---------------------------------------------------------------- timing

class PlayTest : public ::testing::Test {
 protected:
  tr::DomainLease lease_;
  fs::path make_pose_bag(const std::string& name, int n, std::int64_t period_ns) {
    root_ = fresh_dir(name);
    const fs::path dir = root_ / name;
    BagWriter w(dir);
    w.add_topic({"dvpf/it/pose", "dvpf_msgs/msg/PoseStamped", "cdr", {tr::Qos::status(10)}});
    for (int i = 0; i < n; ++i) {
      auto p = msg::testing::random_message<msg::PoseStamped>(static_cast<std::uint64_t>(i));
      p.x_m = i;
      w.write("dvpf/it/pose", 1'765'800'000'000'000'000 + i * period_ns, msg::cdr::encode(p));
    }
    return dir;
  }
  void TearDown() override { fs::remove_all(root_); }
  fs::path root_;
};

// Tests that play keeps the recorded inter-message timing, scaled by the rate: 100 poses 20 ms
// apart are written 20 ms (rate 1) and 10 ms (rate 2) apart (source stamps: mean |error| < 5
// ms) and arrive so (arrival: mean |error| < 6 ms; generous bounds for a loaded 2-core host,
// where an unloaded run measures 0.1 to 0.5 ms); spans within 5 %.
TEST_F(PlayTest, TimingAtRate1And2) {
  const fs::path dir = make_pose_bag("timing", 100, 20'000'000);
  auto play_p = tr::make_participant({tr::Vendor::kCycloneDds, lease_.id(), "player"});
  auto obs = tr::make_participant({tr::Vendor::kCycloneDds, lease_.id(), "observer"});
  for (double rate : {1.0, 2.0}) {
    BagReader reader(dir);
    Collector col(*obs, "dvpf/it/pose", "dvpf_msgs::PoseStamped", tr::Qos::status(200));
    PlayerOptions po;
    po.rate = rate;
    po.wait_for_readers_s = 0.0;
    Player player(*play_p, reader, po);
    ASSERT_TRUE(
        wait_until([&] { return col.matched() >= 1 && player.min_matched_readers() >= 1; }, 30s));
    const PlayStats st = player.play();
    EXPECT_EQ(st.published, 100U);
    ASSERT_TRUE(wait_until([&] { return col.size() >= 100; }, 20s));
    const auto s = col.samples();
    const double expected_ms = 20.0 / rate;
    // Error of the intervals: by the writer's source timestamps (the player's timing) and by the
    // arrival times (what a node sees; adds the receiving side's scheduling on a busy host).
    const auto measure = [&](auto stamp, const char* what) {
      std::vector<double> err;
      for (std::size_t i = 1; i < s.size(); ++i) {
        err.push_back(
            std::abs(static_cast<double>(stamp(s[i]) - stamp(s[i - 1])) * 1e-6 - expected_ms));
      }
      const double mean =
          std::accumulate(err.begin(), err.end(), 0.0) / static_cast<double>(err.size());
      std::sort(err.begin(), err.end());
      const double p95 = err[err.size() * 95 / 100];
      const double span_ms = static_cast<double>(stamp(s.back()) - stamp(s.front())) * 1e-6;
      std::printf(
          "rate %.0f, %s: interval |error| mean %.3f ms, p95 %.3f ms, max %.3f ms; span "
          "%.1f ms (expected %.1f)\n",
          rate, what, mean, p95, err.back(), span_ms, 99 * expected_ms);
      EXPECT_NEAR(span_ms, 99 * expected_ms, 0.05 * 99 * expected_ms + 30.0)
          << what << ", rate " << rate;
      return std::pair{mean, p95};
    };
    const auto [src_mean, src_p95] =
        measure([](const tr::RawSample& x) { return x.source_timestamp_ns; }, "source stamps");
    const auto [arr_mean, arr_p95] =
        measure([](const tr::RawSample& x) { return x.received_ns; }, "arrival");
    // Unloaded: means of 0.1 to 0.5 ms; a busy host (builds on both cores) delays wake-ups.
    EXPECT_LT(src_mean, 5.0) << "rate " << rate;
    EXPECT_LT(arr_mean, 6.0) << "rate " << rate;
    (void)src_p95;
    (void)arr_p95;
  }
}

// Tests `play --clock` at rate 2 (the use_sim_time experiment): the clock stands at the bag's
// start before the first message and then advances at twice wall time on a 100 Hz grid; a
// recorder that stamps with sim time (`record --use-sim-time`) writes the replayed poses on the
// bag's own timeline (each within about a clock tick of its recorded time, the span kept),
// while a recorder stamping with receive times compresses the 1.98 s to about half: the control
// that shows the check can fail.
TEST_F(PlayTest, ClockAtRate2PutsSimTimeRecordingOnTheBagsTimeline) {
  constexpr std::int64_t kStart = 1'765'800'000'000'000'000;
  constexpr std::int64_t kPeriod = 20'000'000;
  const fs::path dir = make_pose_bag("clock", 100, kPeriod);
  auto play_p = tr::make_participant({tr::Vendor::kCycloneDds, lease_.id(), "player"});
  auto rec_p = tr::make_participant({tr::Vendor::kCycloneDds, lease_.id(), "recorder"});
  std::mutex mutex;
  std::vector<std::pair<std::int64_t, Clock::time_point>> ticks;
  tr::SubscriberOptions<msg::Clock> opt;
  opt.on_message = [&](const msg::Clock& c) {
    std::lock_guard lock(mutex);
    ticks.emplace_back(c.clock_ns, Clock::now());
  };
  auto obs = rec_p->create_subscriber<msg::Clock>(topics::kClock, topics::clock_qos(), opt);
  const node::NodeClock sim(*rec_p);
  RecorderOptions sim_o;
  sim_o.topics = {"dvpf/it/pose"};
  sim_o.now_ns = [&sim] { return sim.now_ns(); };
  RecorderOptions wall_o;
  wall_o.topics = {"dvpf/it/pose"};
  BagReader reader(dir);
  PlayerOptions po;
  po.rate = 2.0;
  po.clock_hz = 100.0;
  po.wait_for_readers_s = 0.0;
  po.delay_s = 0.3;
  Player player(*play_p, reader, po);
  {
    Recorder rec_sim(*rec_p, root_ / "sim", sim_o);
    Recorder rec_wall(*rec_p, root_ / "wall", wall_o);
    ASSERT_TRUE(wait_until(
        [&] {
          return player.min_matched_readers() >= 2 && sim.matched_publishers() >= 1 &&
                 obs->matched_publishers() >= 1;
        },
        30s));
    const PlayStats st = player.play();
    EXPECT_EQ(st.published, 100U);
    EXPECT_GE(st.clock_published, 100U);  // 0.3 s standing + about 1 s running, at 100 Hz
    ASSERT_TRUE(wait_until(
        [&] { return rec_sim.stats().received >= 100 && rec_wall.stats().received >= 100; }, 20s));
    rec_sim.stop();
    rec_wall.stop();
  }
  // The clock.
  std::vector<std::pair<std::int64_t, Clock::time_point>> t;
  {
    std::lock_guard lock(mutex);
    t = ticks;
  }
  ASSERT_GE(t.size(), 50U);
  EXPECT_EQ(t.front().first, kStart);
  std::size_t standing = 0;
  for (std::size_t i = 1; i < t.size(); ++i) {
    EXPECT_GE(t[i].first, t[i - 1].first) << "tick " << i;
    if (t[i].first == kStart) ++standing;
  }
  EXPECT_GE(standing, 10U) << "the clock stands at the start during the delay";
  EXPECT_LE(t.back().first, kStart + 99 * kPeriod + 2 * 10'000'000);
  std::size_t first_moving = 0;
  while (first_moving < t.size() && t[first_moving].first == kStart) ++first_moving;
  ASSERT_LT(first_moving + 20, t.size());
  const double bag_s = static_cast<double>(t.back().first - t[first_moving].first) * 1e-9;
  const double wall_s =
      std::chrono::duration<double>(t.back().second - t[first_moving].second).count();
  std::printf("clock: %zu ticks (%zu standing), %.3f s of bag time in %.3f s: rate %.3f\n",
              t.size(), standing, bag_s, wall_s, bag_s / wall_s);
  EXPECT_NEAR(bag_s / wall_s, 2.0, 0.3);
  // The recordings: recorded time of pose i (x_m = i) against its time in the played bag.
  const auto offsets = [&](const fs::path& bag_dir, std::int64_t* span_ns) {
    BagReader r(bag_dir);
    std::vector<double> off;
    BagMessage m;
    std::int64_t first = 0, last = 0;
    while (r.next(m)) {
      const auto p = msg::cdr::decode<msg::PoseStamped>(m.data);
      off.push_back(static_cast<double>(m.timestamp_ns - (kStart + std::llround(p.x_m) * kPeriod)) *
                    1e-6);
      if (off.size() == 1) first = m.timestamp_ns;
      last = m.timestamp_ns;
    }
    *span_ns = last - first;
    return off;
  };
  std::int64_t sim_span = 0, wall_span = 0;
  std::vector<double> sim_off = offsets(root_ / "sim", &sim_span);
  (void)offsets(root_ / "wall", &wall_span);
  ASSERT_EQ(sim_off.size(), 100U);
  std::vector<double> abs_off;
  for (double o : sim_off) abs_off.push_back(std::abs(o));
  std::sort(abs_off.begin(), abs_off.end());
  const double median = abs_off[abs_off.size() / 2], p90 = abs_off[abs_off.size() * 9 / 10];
  std::printf(
      "sim-time recording: |recorded - bag time| median %.1f ms, p90 %.1f ms, max %.1f ms; span "
      "%.3f s (bag 1.980 s); receive-time recording span %.3f s\n",
      median, p90, abs_off.back(), static_cast<double>(sim_span) * 1e-9,
      static_cast<double>(wall_span) * 1e-9);
  // A 100 Hz clock at rate 2 steps 20 ms of bag time: a message is stamped with the last tick.
  EXPECT_LT(median, 25.0);
  EXPECT_LT(p90, 60.0);
  EXPECT_NEAR(static_cast<double>(sim_span) * 1e-9, 1.98, 0.1);
  EXPECT_LT(static_cast<double>(wall_span) * 1e-9, 1.4);  // the control: half the timeline
}

// Tests that a message whose bytes do not decode as its type is skipped and counted, and the
// rest is played.
TEST_F(PlayTest, CorruptMessageIsSkippedAndCounted) {
  const fs::path dir = make_pose_bag("corrupt", 10, 5'000'000);
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open((dir / "corrupt_0.db3").c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, "UPDATE messages SET data = x'0001000001020304' WHERE id = 4", nullptr,
                         nullptr, nullptr),
            SQLITE_OK);
  sqlite3_close(db);
  auto play_p = tr::make_participant({tr::Vendor::kFastDds, lease_.id(), "player"});
  auto obs = tr::make_participant({tr::Vendor::kCycloneDds, lease_.id(), "observer"});
  Collector col(*obs, "dvpf/it/pose", "dvpf_msgs::PoseStamped", tr::Qos::status(100));
  BagReader reader(dir);
  PlayerOptions po;
  po.wait_for_readers_s = 0.0;
  Player player(*play_p, reader, po);
  ASSERT_TRUE(
      wait_until([&] { return col.matched() >= 1 && player.min_matched_readers() >= 1; }, 30s));
  const PlayStats st = player.play();
  EXPECT_EQ(st.published, 9U);
  EXPECT_EQ(st.corrupt_skipped, 1U);
  ASSERT_TRUE(wait_until([&] { return col.size() >= 9; }, 20s));
  for (const auto& s : col.samples()) {
    EXPECT_NE(msg::cdr::decode<msg::PoseStamped>(s.bytes).x_m, 3.0);  // row 4 = pose 3
  }
}

// Tests that play refuses, naming it, a type this build does not know, a changed type (its
// definition hash differs), and a topic that is not in the bag.
TEST_F(PlayTest, UnknownChangedTypesAndMissingTopicsAreRefusedByName) {
  root_ = fresh_dir("types");
  {
    BagWriter w(root_ / "unknown");
    w.add_topic({"chatter", "std_msgs/msg/String", "cdr", {tr::Qos::status(10)}});
    w.write("chatter", 1, std::vector<std::uint8_t>{0, 1, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0});
  }
  auto play_p = tr::make_participant({tr::Vendor::kCycloneDds, lease_.id(), "player"});
  {
    BagReader reader(root_ / "unknown");
    try {
      Player player(*play_p, reader, {});
      FAIL() << "played an unknown type";
    } catch (const BagError& e) {
      EXPECT_TRUE(std::regex_search(
          e.what(), std::regex("topic 'chatter': type 'std_msgs/msg/String' \\(DDS "
                               "'std_msgs::String'\\) is not a message type of this build")))
          << e.what();
    }
  }
  const fs::path changed = make_pose_bag("changed", 3, 1'000'000);
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open((changed / "changed_0.db3").c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, "UPDATE message_definitions SET type_description_hash = 'DVPF01_00'",
                         nullptr, nullptr, nullptr),
            SQLITE_OK);
  sqlite3_close(db);
  {
    BagReader reader(changed);
    try {
      Player player(*play_p, reader, {});
      FAIL() << "played a changed type";
    } catch (const BagError& e) {
      EXPECT_TRUE(std::regex_search(
          e.what(), std::regex("type 'dvpf_msgs/msg/PoseStamped' changed: the bag's definition "
                               "hash DVPF01_00, this build's DVPF01_[0-9a-f]{64}")))
          << e.what();
    }
    PlayerOptions po;
    po.ignore_type_hash = true;
    EXPECT_NO_THROW(Player(*play_p, reader, po));
    po.topics = {"dvpf/it/nothing"};
    EXPECT_THROW(
        {
          try {
            Player player(*play_p, reader, po);
          } catch (const BagError& e) {
            EXPECT_NE(std::string(e.what()).find("topic 'dvpf/it/nothing' is not in the bag"),
                      std::string::npos)
                << e.what();
            throw;
          }
        },
        BagError);
  }
}

// Tests the play command line: --topics picks topics, --remap renames them, --rate and --dds
// are taken, and the process exits 0 after publishing.
TEST_F(PlayTest, CommandLinePlaysSelectedTopicsRemapped) {
  const fs::path dir = make_pose_bag("cli", 20, 5'000'000);
  auto obs = tr::make_participant({tr::Vendor::kCycloneDds, lease_.id(), "observer"});
  Collector renamed(*obs, "dvpf/it/renamed", "dvpf_msgs::PoseStamped", tr::Qos::status(100));
  Collector original(*obs, "dvpf/it/pose", "dvpf_msgs::PoseStamped", tr::Qos::status(100));
  const std::string out = run_capture(
      std::string(DVPF_BAG_EXE) + " play " + dir.string() +
      " --topics dvpf/it/pose --remap dvpf/it/pose:=dvpf/it/renamed --rate 2 --dds fastdds" +
      " --wait-for-readers-s 10 --domain-id " + lease_.id_string() + "; echo exit=$?");
  EXPECT_NE(out.find("published 20 messages"), std::string::npos) << out;
  EXPECT_NE(out.find("exit=0"), std::string::npos) << out;
  EXPECT_TRUE(wait_until([&] { return renamed.size() >= 20; }, 20s)) << renamed.size() << out;
  EXPECT_EQ(original.size(), 0U);
  const std::string bad =
      run_capture(std::string(DVPF_BAG_EXE) + " play " + dir.string() +
                  " --remap nonsense --domain-id " + lease_.id_string() + "; echo exit=$?");
  EXPECT_NE(bad.find("--remap 'nonsense': expected FROM:=TO"), std::string::npos) << bad;
  EXPECT_NE(bad.find("exit=2"), std::string::npos) << bad;
}

// Tests that `record --output` names a new bag by its start time and host ({time}, {host}):
// what a launch file's recorder needs to record a new bag at every start. Two recordings into
// the same pattern a second apart make two bags; a pattern without placeholders that exists
// already is refused (nothing overwritten).
TEST_F(PlayTest, RecordNamesItsBagByStartTimeAndHost) {
  const fs::path root = fresh_dir("named");
  const std::string pattern = (root / "onboard_{host}_{time}").string();
  for (int i = 0; i < 2; ++i) {
    const std::string out = run_capture(std::string(DVPF_BAG_EXE) + " record -o '" + pattern +
                                        "' --all --duration-s 1.1 --domain-id " +
                                        lease_.id_string() + "; echo exit=$?");
    EXPECT_NE(out.find("exit=0"), std::string::npos) << out;
  }
  const std::regex kName("onboard_.+_[0-9]{4}_[0-9]{2}_[0-9]{2}-[0-9]{2}_[0-9]{2}_[0-9]{2}");
  std::vector<std::string> bags;
  for (const auto& e : fs::directory_iterator(root)) {
    const std::string name = e.path().filename().string();
    EXPECT_TRUE(std::regex_match(name, kName)) << name;
    EXPECT_TRUE(fs::exists(e.path() / "metadata.yaml")) << name;
    bags.push_back(name);
  }
  EXPECT_EQ(bags.size(), 2U) << "two recordings a second apart, two bags";
  const std::string again =
      run_capture(std::string(DVPF_BAG_EXE) + " record -o " + (root / bags.front()).string() +
                  " --all --duration-s 0.2 --domain-id " + lease_.id_string() + "; echo exit=$?");
  EXPECT_EQ(again.find("exit=0"), std::string::npos) << again;
}

// ---------------------------------------------------------------- kill -9 drill

class KillDrillTest : public ::testing::Test {
 protected:
  tr::DomainLease lease_;
};

// Tests the crash drill: `dvpf_bag record` killed with SIGKILL while a 100 Hz pose stream
// runs leaves a bag that opens, that `dvpf_bag reindex` makes whole and `dvpf_bag info` lists,
// holding a gap-free prefix of the stream that misses at most 100 ms (10 messages, + 1 in
// flight) of what was published before the kill. Then SIGINT: a clean stop with exit 0.
TEST_F(KillDrillTest, KilledRecorderLosesAtMost100Ms) {
  const fs::path root = fresh_dir("kill");
  const fs::path dir = root / "flight";
  auto src = tr::make_participant({tr::Vendor::kFastDds, lease_.id(), "vehicle"});
  auto pub = src->create_publisher<msg::PoseStamped>("dvpf/it/pose", tr::Qos::status(10));
  NodeProcess rec("recorder",
                  {DVPF_BAG_EXE, "record", "-o", dir.string(), "dvpf/it/pose", "--dds",
                   "cyclonedds", "--domain-id", lease_.id_string()},
                  root / "record.log");
  ASSERT_TRUE(wait_until([&] { return pub->matched_subscribers() >= 1; }, 30s)) << rec.log();
  int sent = 0;
  auto next = Clock::now();
  const auto publish_for = [&](Clock::duration d) {
    const auto end = Clock::now() + d;
    while (Clock::now() < end) {
      msg::PoseStamped p;
      p.header.stamp_ns = sent;
      p.x_m = sent;
      pub->publish(p);
      ++sent;
      next += 10ms;
      std::this_thread::sleep_until(next);  // the 100 Hz stream
    }
  };
  publish_for(2s);
  const int sent_before_kill = sent;
  EXPECT_EQ(rec.stop(10s, SIGKILL), 128 + SIGKILL);
  publish_for(200ms);  // the stream goes on; nobody records it
  // The bag opens (metadata.yaml was written when recording began) ...
  {
    BagReader r(dir);
    EXPECT_GT(r.count_messages()["dvpf/it/pose"], 0U);
  }
  // ... and reindex makes it whole.
  const std::string re = run_capture(std::string(DVPF_BAG_EXE) + " reindex " + dir.string());
  EXPECT_NE(re.find("reindexed"), std::string::npos) << re;
  BagReader r(dir);
  const std::uint64_t n = r.metadata().message_count;
  std::vector<double> xs;
  BagMessage m;
  while (r.next(m)) xs.push_back(msg::cdr::decode<msg::PoseStamped>(m.data).x_m);
  ASSERT_EQ(xs.size(), n);
  ASSERT_FALSE(xs.empty());
  for (std::size_t i = 1; i < xs.size(); ++i) ASSERT_EQ(xs[i], xs[i - 1] + 1.0) << "gap at " << i;
  EXPECT_EQ(xs.front(), 0.0);
  const int lost = sent_before_kill - static_cast<int>(n);
  std::printf("kill -9 drill: published %d before the kill, %llu in the bag, lost %d (%.0f ms)\n",
              sent_before_kill, static_cast<unsigned long long>(n), lost, lost * 10.0);
  EXPECT_LE(lost, 11) << "more than 100 ms lost";
  const std::string info = run_capture(std::string(DVPF_BAG_EXE) + " info " + dir.string());
  EXPECT_NE(info.find("Topic: dvpf/it/pose | Type: dvpf_msgs/msg/PoseStamped | Count: " +
                      std::to_string(n)),
            std::string::npos)
      << info;

  // A clean stop: SIGINT, exit 0, a bag whose metadata needs no reindex. (A new topic: the
  // killed recorder may still count as matched until its lease expires.)
  const fs::path dir2 = root / "clean";
  auto pub2 = src->create_publisher<msg::PoseStamped>("dvpf/it/pose2", tr::Qos::status(10));
  NodeProcess rec2(
      "recorder",
      {DVPF_BAG_EXE, "record", "-o", dir2.string(), "--all", "--domain-id", lease_.id_string()},
      root / "record2.log");
  ASSERT_TRUE(wait_until([&] { return pub2->matched_subscribers() >= 1; }, 30s)) << rec2.log();
  for (int i = 0; i < 30; ++i) {
    pub2->publish(msg::testing::random_message<msg::PoseStamped>(static_cast<std::uint64_t>(i)));
    std::this_thread::sleep_for(10ms);  // a 100 Hz stream
  }
  EXPECT_EQ(rec2.stop(20s, SIGINT), 0) << rec2.log();
  BagReader r2(dir2);
  EXPECT_EQ(r2.metadata().message_count, 30U) << rec2.log();
  EXPECT_EQ(r2.count_messages()["dvpf/it/pose2"], 30U);
  // Who recorded it (metadata custom_data): the tool and version, the host, when, how.
  std::map<std::string, std::string> who(r2.metadata().custom_data.begin(),
                                         r2.metadata().custom_data.end());
  EXPECT_EQ(who["dvpf.recorded_by"].rfind("dvpf_bag 0.1.0", 0), 0U) << who["dvpf.recorded_by"];
  EXPECT_FALSE(who["dvpf.host"].empty());
  EXPECT_GT(std::stoll(who["dvpf.record_started_ns"]), 1'600'000'000'000'000'000LL);
  EXPECT_NE(who["dvpf.command_line"].find("dvpf_bag record -o " + dir2.string() + " --all"),
            std::string::npos)
      << who["dvpf.command_line"];
  fs::remove_all(root);
}

// Tests a full disk during `dvpf_bag record`: on a 1 MiB tmpfs mounted for the test (root
// only; skipped otherwise, naming why), a reliable 100 Hz stream of 12 KB clouds fills the disk;
// the recorder stops by itself with an error naming the bag's file and "the disk is full",
// exits 1, and the bag written so far opens on the full disk and holds a gap-free prefix of the
// stream (what was committed), every message decodable.
TEST_F(KillDrillTest, FullDiskStopsRecordingAndKeepsTheBagReadable) {
  const fs::path root = fresh_dir("full");
  const fs::path disk = root / "disk";
  fs::create_directories(disk);
  if (::geteuid() != 0) GTEST_SKIP() << "needs root to mount a small tmpfs";
  if (::mount("tmpfs", disk.c_str(), "tmpfs", 0, "size=1m") != 0) {
    GTEST_SKIP() << "cannot mount a tmpfs on " << disk << ": " << std::strerror(errno);
  }
  struct Unmount {
    fs::path path;
    ~Unmount() {
      if (!path.empty()) ::umount2(path.c_str(), MNT_DETACH);
    }
  } unmount{disk};
  const fs::path dir = disk / "flight";
  auto src = tr::make_participant({tr::Vendor::kCycloneDds, lease_.id(), "camera"});
  auto pub = src->create_publisher<msg::PointCloud>("dvpf/it/cloud", tr::Qos::status(10));
  NodeProcess rec("recorder",
                  {DVPF_BAG_EXE, "record", "-o", dir.string(), "dvpf/it/cloud", "--dds",
                   "cyclonedds", "--domain-id", lease_.id_string()},
                  root / "record.log");
  ASSERT_TRUE(wait_until([&] { return pub->matched_subscribers() >= 1; }, 30s)) << rec.log();
  std::atomic<bool> stop{false};
  std::atomic<int> sent{0};
  std::thread publisher([&] {
    auto next = Clock::now();
    while (!stop.load() && sent.load() < 3000) {  // 3000 x 12 KB: 36 MB, far beyond 1 MiB
      msg::PointCloud c;
      c.header.stamp_ns = sent.load();
      c.xyz_m.assign(3000, static_cast<float>(sent.load()));
      if (pub->publish(c)) ++sent;
      next += 10ms;
      std::this_thread::sleep_until(next);  // the 100 Hz stream
    }
  });
  // Signal 0: only waits for the recorder to stop by itself.
  const int status = rec.stop(60s, 0);
  stop.store(true);
  publisher.join();
  EXPECT_EQ(status, 1) << rec.log();
  const std::string log = rec.log();
  EXPECT_NE(log.find("the disk is full"), std::string::npos) << log;
  EXPECT_NE(log.find((dir / "flight_0.db3").string()), std::string::npos) << log;
  if (const auto at = log.find("[error]"); at != std::string::npos) {
    std::printf("recorder: %s\n", log.substr(at, log.find('\n', at) - at).c_str());
  }
  // The bag opens on the still full disk; its committed messages are a gap-free prefix.
  BagReader r(dir);
  const std::uint64_t n = r.count_messages()["dvpf/it/cloud"];
  std::vector<std::int64_t> stamps;
  BagMessage m;
  while (r.next(m)) stamps.push_back(msg::cdr::decode<msg::PointCloud>(m.data).header.stamp_ns);
  std::printf("full disk: %d clouds of 12 KB published, %zu in the bag (1 MiB tmpfs)\n",
              sent.load(), stamps.size());
  ASSERT_EQ(stamps.size(), n);
  ASSERT_GT(n, 10U) << "the bag should hold what was committed before the disk filled";
  EXPECT_LT(n, static_cast<std::uint64_t>(sent.load()));
  for (std::size_t i = 1; i < stamps.size(); ++i) {
    ASSERT_EQ(stamps[i], stamps[i - 1] + 1) << "gap at " << i;
  }
  EXPECT_EQ(r.corrupt_rows(), 0U);
  ::umount2(disk.c_str(), MNT_DETACH);
  unmount.path.clear();
  fs::remove_all(root);
}

}  // namespace
}  // namespace dvpf::bag
