#include "dvpf/bag/player.hpp"

#include <algorithm>
#include <iostream>
#include <optional>
#include <set>
#include <stdexcept>
#include <thread>

#include "dvpf/bag/error.hpp"
#include "dvpf/bag/type_registry.hpp"
#include "dvpf/core/duration.hpp"
#include "dvpf/msg/cdr.hpp"
#include "dvpf/transport/raw.hpp"
#include "dvpf/transport/topics.hpp"
#include "time_span.hpp"

namespace dvpf::bag {

namespace tr = dvpf::transport;
using Clock = std::chrono::steady_clock;

struct Player::Out {
  std::string topic;  // published on (after remapping)
  std::string dds_type;
  msg::MsgKind kind{};
  bool latched = false;
  std::unique_ptr<tr::RawWriter> writer;
};

std::map<std::string, std::string> parse_remaps(const std::vector<std::string>& args) {
  std::map<std::string, std::string> out;
  for (const auto& a : args) {
    const auto p = a.find(":=");
    if (p == std::string::npos || p == 0 || p + 2 >= a.size()) {
      throw std::invalid_argument("--remap '" + a + "': expected FROM:=TO");
    }
    out[a.substr(0, p)] = a.substr(p + 2);
  }
  return out;
}

Player::Player(tr::Participant& participant, BagReader& reader, PlayerOptions options)
    : participant_(participant), reader_(reader), options_(std::move(options)) {
  if (!(options_.rate > 0.0)) throw BagError("play: the rate must be > 0");
  if (!(options_.start_offset_s >= 0.0)) throw BagError("play: the start offset must be >= 0");
  if (!(options_.clock_hz >= 0.0 && options_.clock_hz <= 10000.0)) {
    throw BagError("play: the clock rate must be in [0, 10000] Hz");
  }
  const auto& topics = reader_.topics();
  std::set<std::string> selected;
  if (options_.topics.empty()) {
    for (const auto& [name, t] : topics) selected.insert(name);
  } else {
    for (const auto& name : options_.topics) {
      if (!topics.count(name)) {
        std::string have;
        for (const auto& [n, t] : topics) have += (have.empty() ? "" : ", ") + n;
        throw BagError(reader_.dir().string() + ": topic '" + name +
                       "' is not in the bag (it has: " + have + ")");
      }
      selected.insert(name);
    }
  }
  for (const auto& [from, to] : options_.remap) {
    if (!topics.count(from)) {
      throw BagError(reader_.dir().string() + ": --remap " + from + ":=" + to +
                     ": no such topic in the bag");
    }
  }
  for (const std::string& name : selected) {
    const TopicInfo& t = topics.at(name);
    if (t.serialization_format != "cdr") {
      throw BagError(reader_.dir().string() + ": topic '" + name + "': serialization format '" +
                     t.serialization_format + "' (only cdr plays)");
    }
    const auto stored = reader_.definitions().find(t.type);
    std::string dds = dds_type_name(t.type);
    if (stored != reader_.definitions().end()) {
      if (auto d = dds_name_in_definition(stored->second.text)) dds = *d;
    }
    const auto kind = tr::kind_of_type_name(dds);
    const auto mine = definition_of(dds);
    if (!kind || !mine) {
      throw BagError(reader_.dir().string() + ": topic '" + name + "': type '" + t.type +
                     "' (DDS '" + dds +
                     "') is not a message type of this build; leave the topic out with --topics");
    }
    if (stored == reader_.definitions().end()) {
      std::cerr << "[warn] dvpf_bag play: " << reader_.dir().string() << ": no definition of '"
                << t.type << "' in the bag; its layout is not checked\n";
    } else if (stored->second.hash != mine->hash) {
      const std::string problem = reader_.dir().string() + ": type '" + t.type +
                                  "' changed: the bag's definition hash " + stored->second.hash +
                                  ", this build's " + mine->hash +
                                  " (recorded by a build with another IDL)";
      if (!options_.ignore_type_hash) {
        throw BagError(problem + "; play it anyway with --ignore-type-hash");
      }
      std::cerr << "[warn] dvpf_bag play: " << problem << "\n";
    }
    auto out = std::make_unique<Out>();
    const auto remap = options_.remap.find(name);
    out->topic = remap == options_.remap.end() ? name : remap->second;
    out->dds_type = dds;
    out->kind = *kind;
    out->latched = t.latched();
    tr::Qos q = tr::Qos::status(100);
    if (!t.offered_qos.empty() && !t.reliable()) q.reliability = tr::Reliability::kBestEffort;
    if (out->latched) {
      q.durability = tr::Durability::kTransientLocal;
      q.depth = 1;
    }
    // The strictest deadline offered (a reader requesting one matches only a writer offering
    // one at least as short).
    for (const auto& o : t.offered_qos) {
      if (o.deadline > tr::Duration::zero() &&
          (q.deadline == tr::Duration::zero() || o.deadline < q.deadline)) {
        q.deadline = o.deadline;
      }
    }
    out->writer = participant_.create_raw_writer(out->topic, dds, q);
    outs_[name] = std::move(out);
  }
  reader_.set_topics(selected);
  if (options_.clock_hz > 0.0) {
    if (selected.count(topics::kClock)) {
      throw BagError(reader_.dir().string() + ": the bag has a recorded '" + topics::kClock +
                     "'; play it as recorded (without --clock) or leave it out with --topics");
    }
    clock_ = participant_.create_publisher<msg::Clock>(topics::kClock, topics::clock_qos());
  }
}

Player::~Player() = default;

int Player::min_matched_readers() const {
  int m = -1;
  for (const auto& [name, o] : outs_) {
    const int n = o->writer->matched();
    m = m < 0 ? n : std::min(m, n);
  }
  return std::max(m, 0);
}

void Player::publish_clock(Clock::time_point now, PlayStats& st) {
  const double elapsed_ns =
      clock_paused_
          ? 0.0
          : std::chrono::duration<double, std::nano>(now - loop_t0_).count() * options_.rate;
  msg::Clock c;
  c.clock_ns = loop_base_ns_ + static_cast<std::int64_t>(elapsed_ns);
  if (clock_->publish(c)) ++st.clock_published;
}

bool Player::wait_until(Clock::time_point t, PlayStats& st) {
  const auto period = clock_ ? std::chrono::duration_cast<Clock::duration>(
                                   std::chrono::duration<double>(1.0 / options_.clock_hz))
                             : Clock::duration::zero();
  for (;;) {
    if (options_.should_stop && options_.should_stop()) return false;
    auto now = Clock::now();
    if (clock_ && now >= next_tick_) {
      publish_clock(now, st);
      // The next tick on the grid (ticks missed while busy are skipped, not bunched).
      while (next_tick_ <= now) next_tick_ += period;
    }
    if (now >= t) return true;
    // Wake for the message, the next clock tick or the stop check, whichever is first.
    auto wake = std::min(t, now + std::chrono::milliseconds(20));
    if (clock_) wake = std::min(wake, next_tick_);
    std::this_thread::sleep_until(wake);
  }
}

bool Player::publish(const BagMessage& m, PlayStats& st) {
  const auto it = outs_.find(m.topic);
  if (it == outs_.end()) return false;
  Out& o = *it->second;
  bool ok = true;
  try {
    msg::visit_kind(o.kind, [&](auto t) {
      using T = typename decltype(t)::type;
      (void)msg::cdr::decode<T>(m.data);
    });
  } catch (const msg::cdr::DecodeError& e) {
    ok = false;
    if (++st.corrupt_skipped <= 5) {
      std::cerr << "[warn] dvpf_bag play: skipping a corrupt message on '" << m.topic << "' at "
                << m.timestamp_ns << " ns: " << e.what() << "\n";
    }
  }
  if (!ok) return false;
  (o.writer->write(m.data) ? st.published : st.failed) += 1;
  return true;
}

PlayStats Player::play() {
  PlayStats st;
  const auto stop = [&] { return options_.should_stop && options_.should_stop(); };
  // Discovery: each writer matches at least one reader and all that discovery reports on its
  // topic (nobody listening: the whole wait).
  const auto wait_deadline =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(
                         std::chrono::duration<double>(options_.wait_for_readers_s));
  while (Clock::now() < wait_deadline && !stop()) {
    bool all = true;
    std::vector<tr::EndpointInfo> eps;
    try {
      eps = participant_.discovered_endpoints();
    } catch (const std::exception&) {
      break;
    }
    for (const auto& [name, o] : outs_) {
      int readers = 0;
      for (const auto& e : eps) readers += (!e.is_writer && e.topic == o->topic) ? 1 : 0;
      if (o->writer->matched() < std::max(1, readers)) all = false;
    }
    if (all) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));  // discovery polling
  }
  const BagMetadata& md = reader_.metadata();
  const std::int64_t offset_ns = core::to_nanos(options_.start_offset_s);
  const std::int64_t base = md.starting_time_ns + offset_ns;
  // The readers' side of the match (see PlayerOptions::delay_s): not observable from here.
  // The clock already runs, standing at the start (as a paused rosbag2 player's), so that
  // sim-time nodes have a time before the first message.
  const auto delay_end = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                            std::chrono::duration<double>(options_.delay_s));
  clock_paused_ = true;
  loop_base_ns_ = base;
  next_tick_ = Clock::now();
  if (!wait_until(delay_end, st)) st.stopped = true;
  clock_paused_ = false;
  const double duration_s = static_cast<double>(md.duration_ns) * 1e-9;
  const std::uint64_t corrupt_before = reader_.corrupt_rows();
  for (; !st.stopped;) {
    if (offset_ns > 0) {
      // Latched topics first: the last message of each before the offset.
      std::map<std::string, BagMessage> last;
      reader_.seek(md.starting_time_ns);
      BagMessage m;
      while (reader_.next(m) && m.timestamp_ns < base) {
        if (outs_.at(m.topic)->latched) last[m.topic] = m;
      }
      for (const auto& [t, lm] : last) publish(lm, st);
    }
    reader_.seek(base);
    const auto t0 = Clock::now();
    loop_t0_ = t0;
    loop_base_ns_ = base;
    next_tick_ = t0;  // a tick at the start: the bag's time before its first message
    auto next_progress = t0;
    BagMessage m;
    while (reader_.next(m)) {
      const auto due =
          t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double, std::nano>(
                   static_cast<double>(span_ns(m.timestamp_ns, base)) / options_.rate));
      if (!wait_until(due, st)) {
        st.stopped = true;
        break;
      }
      publish(m, st);
      if (options_.on_progress && Clock::now() >= next_progress) {
        next_progress += std::chrono::seconds(1);
        options_.on_progress(
            static_cast<double>(span_ns(m.timestamp_ns, md.starting_time_ns)) * 1e-9, duration_s);
      }
    }
    if (st.stopped || !options_.loop || stop()) break;
    ++st.loops;
  }
  st.stopped = st.stopped || stop();
  st.corrupt_skipped += reader_.corrupt_rows() - corrupt_before;
  // Reliable readers get the last samples before the writers go (a short bag is otherwise
  // over, and the process gone, before discovery on the reader's side has caught up).
  if (!st.stopped) {
    const auto ack_deadline =
        Clock::now() + std::chrono::duration_cast<Clock::duration>(
                           std::chrono::duration<double>(options_.wait_for_readers_s));
    for (const auto& [name, o] : outs_) {
      const auto left = ack_deadline - Clock::now();
      if (left <= Clock::duration::zero()) break;
      if (!o->writer->wait_for_acknowledgments(std::chrono::duration_cast<tr::Duration>(left)))
        ++st.unacknowledged_topics;
    }
  }
  return st;
}

}  // namespace dvpf::bag
