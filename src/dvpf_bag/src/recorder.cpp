#include "dvpf/bag/recorder.hpp"

#include <algorithm>
#include <iostream>
#include <set>

#include "dvpf/bag/error.hpp"
#include "dvpf/bag/type_registry.hpp"
#include "dvpf/transport/error.hpp"

namespace dvpf::bag {

namespace tr = dvpf::transport;

struct Recorder::Subscription {
  std::size_t index = 0;
  std::string topic;
  std::string type;  // DDS name
  std::set<std::string> writer_guids;
  std::vector<tr::Qos> offered;
  std::unique_ptr<tr::RawReader> reader;
  std::atomic<bool> ready{false};
  std::mutex drain_mutex;
};

bool Recorder::selected(const RecorderOptions& o, const std::string& topic) {
  if (!o.exclude_regex.empty() && std::regex_search(topic, std::regex(o.exclude_regex))) {
    return false;
  }
  if (o.all) return true;
  return std::find(o.topics.begin(), o.topics.end(), topic) != o.topics.end();
}

Recorder::Recorder(tr::Participant& participant, std::filesystem::path dir, RecorderOptions options)
    : participant_(participant),
      dir_(std::move(dir)),
      options_(std::move(options)),
      writer_(dir_, options_.writer) {
  if (!options_.exclude_regex.empty()) {
    try {
      (void)std::regex(options_.exclude_regex);
    } catch (const std::regex_error& e) {
      throw BagError("--exclude '" + options_.exclude_regex +
                     "': not a regular expression: " + e.what());
    }
  }
  if (!options_.all && options_.topics.empty()) {
    throw BagError("record: no topics given (a list of topics, or all)");
  }
  writer_thread_ = std::thread([this] { writer_loop(); });
  discovery_thread_ = std::thread([this] { discovery_loop(); });
}

Recorder::~Recorder() {
  try {
    stop();
  } catch (const std::exception& e) {
    std::cerr << "[error] dvpf_bag record: " << e.what() << "\n";
  }
}

void Recorder::discovery_loop() {
  std::set<std::string> refused;  // topics whose type the backend cannot record raw
  while (!stop_.load()) {
    std::vector<tr::EndpointInfo> eps;
    try {
      eps = participant_.discovered_endpoints();
    } catch (const std::exception& e) {
      std::lock_guard lock(mutex_);
      error_ = std::string("discovery: ") + e.what();
      return;
    }
    std::map<std::string, std::vector<const tr::EndpointInfo*>> writers;
    for (const auto& e : eps) {
      if (e.is_writer && selected(options_, e.topic)) writers[e.topic].push_back(&e);
    }
    for (const auto& [topic, ws] : writers) {
      Subscription* existing = nullptr;
      {
        std::lock_guard lock(subs_mutex_);
        for (auto& s : subs_) {
          if (s->topic == topic) existing = s.get();
        }
      }
      if (existing) {
        // New writers on a recorded topic: their QoS joins the topic's offered list.
        bool changed = false;
        for (const auto* w : ws) {
          if (existing->writer_guids.insert(w->guid).second) {
            existing->offered.push_back(w->qos);
            changed = true;
            if (w->type_name != existing->type) {
              std::cerr << "[warn] dvpf_bag record: topic '" << topic << "': writer of type '"
                        << w->type_name << "', recording '" << existing->type << "'\n";
            }
          }
        }
        if (changed) {
          std::lock_guard lock(mutex_);
          pending_topics_.push_back(
              TopicInfo{topic, ros_type_name(existing->type), "cdr", existing->offered});
        }
        continue;
      }
      if (refused.count(topic)) continue;
      std::vector<tr::Qos> offered;
      for (const auto* w : ws) offered.push_back(w->qos);
      try {
        subscribe(topic, ws.front()->type_name, offered);
        std::lock_guard lock(subs_mutex_);
        for (const auto* w : ws) subs_.back()->writer_guids.insert(w->guid);
      } catch (const tr::TransportError& e) {
        refused.insert(topic);
        std::cerr << "[warn] dvpf_bag record: not recording '" << topic << "': " << e.what()
                  << "\n";
      }
    }
    std::this_thread::sleep_for(options_.discovery_period);  // the polling period
  }
}

void Recorder::subscribe(const std::string& topic, const std::string& type,
                         const std::vector<tr::Qos>& offered) {
  auto s = std::make_unique<Subscription>();
  s->topic = topic;
  s->type = type;
  s->offered = offered;
  tr::Qos q = tr::Qos::sensor(options_.reader_depth);
  const bool all_reliable = std::all_of(offered.begin(), offered.end(), [](const tr::Qos& o) {
    return o.reliability == tr::Reliability::kReliable;
  });
  const bool all_latched = std::all_of(offered.begin(), offered.end(), [](const tr::Qos& o) {
    return o.durability == tr::Durability::kTransientLocal;
  });
  if (all_reliable) q.reliability = tr::Reliability::kReliable;
  if (all_latched) q.durability = tr::Durability::kTransientLocal;
  {
    std::lock_guard lock(mutex_);
    s->index = stats_.topics.size();
    stats_.topics.push_back(topic);
    pending_topics_.push_back(TopicInfo{topic, ros_type_name(type), "cdr", offered});
  }
  Subscription* raw = s.get();
  s->reader = participant_.create_raw_reader(topic, type, q, [this, raw] { drain(raw, true); });
  {
    std::lock_guard lock(subs_mutex_);
    subs_.push_back(std::move(s));
  }
  raw->ready.store(true);
  drain(raw, false);  // samples that arrived before `ready`
}

void Recorder::drain(Subscription* s, bool from_middleware) {
  // Fast DDS calls on_data_available holding the reader's lock, which take() needs: the
  // middleware thread never waits for drain_mutex (another thread draining takes its sample;
  // the writer thread's periodic drain picks up what a skipped callback left).
  std::unique_lock guard(s->drain_mutex, std::defer_lock);
  if (from_middleware) {
    if (!guard.try_lock()) return;
  } else {
    guard.lock();
  }
  // Checked under drain_mutex, where stop() clears it: a drain never runs across the reader's
  // reset (unique_ptr::reset nulls the pointer before it deletes the reader).
  if (!s->ready.load()) return;
  std::vector<Item> items;
  while (auto sample = s->reader->take()) {
    const std::int64_t stamp = options_.now_ns ? options_.now_ns() : sample->received_ns;
    items.push_back(Item{s->index, stamp, std::move(sample->bytes)});
  }
  if (items.empty()) return;
  std::lock_guard lock(mutex_);
  stats_.received += items.size();
  stats_.per_topic[s->topic] += items.size();
  for (auto& it : items) queue_.push_back(std::move(it));
}

void Recorder::writer_loop() {
  bool failed = false;
  for (;;) {
    {
      std::lock_guard lock(subs_mutex_);
      for (auto& sub : subs_) drain(sub.get(), false);
    }
    std::deque<Item> items;
    std::vector<TopicInfo> topics;
    std::vector<std::string> names;
    bool stopping = false;
    {
      std::unique_lock lock(mutex_);
      cv_.wait_for(lock, options_.commit_period, [this] { return stopped_.load(); });
      items.swap(queue_);
      topics.swap(pending_topics_);
      names = stats_.topics;
      stopping = stopped_.load();
    }
    if (!failed) {
      try {
        for (const auto& t : topics) writer_.add_topic(t);
        for (const auto& it : items) writer_.write(names[it.sub], it.received_ns, it.bytes);
        writer_.commit();
        std::lock_guard lock(mutex_);
        stats_.written = writer_.messages_written();
      } catch (const std::exception& e) {
        failed = true;
        std::lock_guard lock(mutex_);
        error_ = e.what();
        std::cerr << "[error] dvpf_bag record: " << e.what()
                  << " (recording stopped; what was committed stays readable)\n";
      }
    }
    if (failed) {
      std::lock_guard lock(mutex_);
      stats_.write_errors += items.size();
    }
    if (stopping) {
      std::lock_guard lock(mutex_);
      if (queue_.empty()) return;
    }
  }
}

void Recorder::stop() {
  if (stop_.exchange(true)) return;
  if (discovery_thread_.joinable()) discovery_thread_.join();
  {
    std::vector<std::unique_ptr<Subscription>> subs;
    {
      std::lock_guard lock(subs_mutex_);
      subs.swap(subs_);
    }
    for (auto& s : subs) {
      drain(s.get(), false);
      {
        std::lock_guard guard(s->drain_mutex);  // a drain in progress finishes first
        s->ready.store(false);
      }
      s->reader.reset();  // not under drain_mutex: the middleware waits for its callbacks
    }
  }
  {
    std::lock_guard lock(mutex_);
    stopped_.store(true);
  }
  cv_.notify_all();
  if (writer_thread_.joinable()) writer_thread_.join();
  std::string err;
  {
    std::lock_guard lock(mutex_);
    err = error_;
  }
  writer_.close();
  std::lock_guard lock(mutex_);
  stats_.written = writer_.messages_written();
  if (!err.empty()) throw BagError(err);
}

RecorderStats Recorder::stats() const {
  std::lock_guard lock(mutex_);
  return stats_;
}

std::string Recorder::error() const {
  std::lock_guard lock(mutex_);
  return error_;
}

}  // namespace dvpf::bag
