// Records DDS topics into a bag, type-agnostic: raw (serialized) samples through the transport
// (dvpf/transport/raw.hpp), so a message added to the IDL needs no change here. A discovery
// thread polls the participant's discovered writers (every `discovery_period`) and subscribes
// to each wanted topic as soon as it appears, with a QoS every writer of it accepts (reliable /
// transient local when all writers offer it: latched topics are recorded from their first,
// transient-local sample). Samples are queued on the middleware thread and written by a writer
// thread in transactions of at most 50 ms (BagWriter), stamped with their receive time.
// One participant hears writers of both vendors (they interoperate on the wire).
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "dvpf/bag/bag_writer.hpp"
#include "dvpf/transport/participant.hpp"

namespace dvpf::bag {

struct RecorderOptions {
  bool all = false;                 ///< every topic discovered (else `topics`)
  std::vector<std::string> topics;  ///< topics to record (DDS names)
  std::string exclude_regex;        ///< topics matching it are never recorded (ECMAScript)
  WriterOptions writer;
  int reader_depth = 1000;  ///< keep-last depth of each raw reader
  std::chrono::milliseconds discovery_period{50};
  std::chrono::milliseconds commit_period{50};
  /// When set, each sample is stamped with now_ns() when it is taken from the reader (sim
  /// time: node::NodeClock on topics::kClock, `record --use-sim-time`) instead of its receive
  /// time on the system clock.
  std::function<std::int64_t()> now_ns;
};

struct RecorderStats {
  std::uint64_t received = 0;  ///< samples taken from DDS
  std::uint64_t written = 0;   ///< messages in the bag
  std::uint64_t write_errors = 0;
  std::map<std::string, std::uint64_t> per_topic;  ///< received per topic
  std::vector<std::string> topics;                 ///< subscribed so far
};

class Recorder {
 public:
  /// Opens the bag (BagWriter: throws BagError) and starts the threads.
  Recorder(transport::Participant& participant, std::filesystem::path dir, RecorderOptions options);
  ~Recorder();  ///< stop()
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  /// Stops subscribing, writes what was received, closes the bag. Idempotent. Rethrows the
  /// writer thread's error, if any (a full disk).
  void stop();
  RecorderStats stats() const;
  /// The writer thread's error ("" while none).
  std::string error() const;
  const std::filesystem::path& dir() const { return dir_; }

  /// True when `topic` is selected by the options (all / list, minus exclude).
  static bool selected(const RecorderOptions& o, const std::string& topic);

 private:
  struct Subscription;
  struct Item {
    std::size_t sub = 0;
    std::int64_t received_ns = 0;
    std::vector<std::uint8_t> bytes;
  };
  void discovery_loop();
  void writer_loop();
  void subscribe(const std::string& topic, const std::string& type,
                 const std::vector<transport::Qos>& offered);
  void drain(Subscription* s, bool from_middleware);

  transport::Participant& participant_;
  std::filesystem::path dir_;
  RecorderOptions options_;
  BagWriter writer_;

  mutable std::mutex mutex_;  // guards queue_, pending_topics_, stats_, error_
  std::condition_variable cv_;
  std::deque<Item> queue_;
  std::vector<TopicInfo> pending_topics_;
  RecorderStats stats_;
  std::string error_;

  std::mutex subs_mutex_;  // guards subs_ (discovery thread adds, stop() clears)
  std::vector<std::unique_ptr<Subscription>> subs_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> stopped_{false};
  std::thread discovery_thread_;
  std::thread writer_thread_;
};

}  // namespace dvpf::bag
