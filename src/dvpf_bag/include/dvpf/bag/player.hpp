// Plays a bag back onto DDS: one raw writer per topic with the recorded QoS (reliable /
// transient local as the writers offered), the recorded inter-message timing (receive
// timestamps) scaled by `rate`, latched topics first (for each transient-local topic its last
// message before the start offset is published before the timed stream). The vendor that plays
// is independent of the one that recorded (the bytes are the same CDR). Before playing, the
// types are checked against this build: a DVPF type whose definition hash in the bag differs
// from this build's, or a type this build does not know, is a BagError naming the type
// (leave such topics out with `topics`). A message whose bytes do not decode as its type is
// skipped and counted, as are rows the reader could not read.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "dvpf/bag/bag_reader.hpp"
#include "dvpf/transport/participant.hpp"

namespace dvpf::bag {

struct PlayerOptions {
  double rate = 1.0;                         ///< > 0; 2: twice as fast
  bool loop = false;                         ///< start over at the end (until stopped)
  double start_offset_s = 0.0;               ///< skip the first S seconds of the bag
  std::vector<std::string> topics;           ///< play only these (empty: all)
  std::map<std::string, std::string> remap;  ///< recorded topic -> topic to publish on
  /// Wait up to this long, before the first message, for each writer to match at least one
  /// reader and every reader discovery reports on its topic; and, after the last message, for
  /// the matched reliable readers to acknowledge every sample.
  double wait_for_readers_s = 2.0;
  /// Then wait this long more before the first message (>= 0). A reader matches a new writer
  /// a moment after the writer has matched the reader (each side learns of the other by its
  /// own discovery), and drops a sample that arrives in between; the writer cannot see when
  /// that moment has passed (measured: the first of 20 poses lost, Fast DDS player -> Cyclone
  /// reader on a loaded 2-core host). rosbag2's `play --delay` answers the same race.
  double delay_s = 0.0;
  bool ignore_type_hash = false;  ///< play a changed type anyway (warn)
  /// > 0: publish the bag's time (msg::Clock on topics::kClock) at this rate while playing,
  /// as rosbag2's `play --clock`: the recorded time of the current position (the first
  /// message's time at the start, advancing at `rate` times wall time). Nodes with
  /// use_sim_time run on it. 0: no clock.
  double clock_hz = 0.0;
  /// Called about once a second with (position, duration) in seconds.
  std::function<void(double, double)> on_progress;
  /// Stop when it returns true (checked at least every 20 ms; default: SIGINT / SIGTERM).
  std::function<bool()> should_stop;
};

struct PlayStats {
  std::uint64_t published = 0;
  std::uint64_t failed = 0;           ///< writes the middleware refused
  std::uint64_t corrupt_skipped = 0;  ///< messages that do not decode, rows not readable
  std::uint64_t loops = 0;
  std::uint64_t clock_published = 0;  ///< msg::Clock samples (clock_hz > 0)
  bool stopped = false;               ///< ended by should_stop
  /// Topics whose matched reliable readers had not acknowledged every sample within
  /// wait_for_readers_s after the last one (wait_for_acknowledgments).
  std::uint64_t unacknowledged_topics = 0;
};

class Player {
 public:
  /// Checks the types and creates the writers. Throws BagError.
  Player(transport::Participant& participant, BagReader& reader, PlayerOptions options);
  ~Player();
  Player(const Player&) = delete;
  Player& operator=(const Player&) = delete;

  /// Plays until the end (or, with loop, until stopped). Blocks.
  PlayStats play();
  /// The fewest readers any of the writers has matched (a volatile reader gets only what is
  /// written after both ends matched: tests wait for this before play()).
  int min_matched_readers() const;

 private:
  struct Out;
  /// Sleeps until `t`, publishing the clock on its ticks meanwhile. False when stopped.
  bool wait_until(std::chrono::steady_clock::time_point t, PlayStats& st);
  void publish_clock(std::chrono::steady_clock::time_point now, PlayStats& st);
  bool publish(const BagMessage& m, PlayStats& st);

  transport::Participant& participant_;
  BagReader& reader_;
  PlayerOptions options_;
  std::map<std::string, std::unique_ptr<Out>> outs_;  // by recorded topic
  std::unique_ptr<transport::Publisher<msg::Clock>> clock_;
  // The current loop's start (wall) and its bag time, and the next clock tick.
  std::chrono::steady_clock::time_point loop_t0_{};
  std::int64_t loop_base_ns_ = 0;
  bool clock_paused_ = false;  // the clock stands at loop_base_ns_
  std::chrono::steady_clock::time_point next_tick_{};
};

/// Parses "A:=B" remapping arguments. Throws std::invalid_argument naming the bad one.
std::map<std::string, std::string> parse_remaps(const std::vector<std::string>& args);

}  // namespace dvpf::bag
