// The vendor-neutral transport: a Participant creates typed publishers and subscribers on
// named topics. Backends (Cyclone DDS, Fast DDS, in-process) implement the two type-erased
// factory methods; node code only sees the typed role interfaces below.
//
// Discovery: a reliable VOLATILE subscriber only gets samples written after BOTH ends have
// matched (a reader that has not yet discovered a writer drops its data, seen with a Cyclone
// reader and a Fast DDS writer). Wait with Publisher::wait_for_subscribers() and
// Subscriber::wait_for_publishers(), or use a transient-local QoS.
//
// Threading: a Participant's create_* calls are made from one thread at a time. publish()
// and take() are thread-safe. Subscriber callbacks run on a middleware thread (DDS listener)
// or, in-process, on the publishing thread; they must return quickly (a long job would stall
// delivery): queue work for the node's own thread instead.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "dvpf/msg/fields.hpp"
#include "dvpf/msg/messages.hpp"
#include "dvpf/msg/validation.hpp"
#include "dvpf/transport/error.hpp"
#include "dvpf/transport/qos.hpp"
#include "dvpf/transport/raw.hpp"

namespace dvpf::transport {

// ---------------------------------------------------------------- role interfaces

/// Publishes messages of type T on one topic.
template <class T>
class Publisher {
 public:
  virtual ~Publisher() = default;
  /// Sends `m`. Returns false (and counts it) when the middleware refused the write, e.g. a
  /// reliable queue stayed full; never throws for that.
  virtual bool publish(const T& m) = 0;
  /// Number of matched subscribers (all vendors and processes).
  virtual int matched_subscribers() const = 0;
  /// Number of publish() calls that failed.
  virtual std::uint64_t failed_publishes() const = 0;

  /// Waits (polling every millisecond) until at least `n` subscribers matched.
  bool wait_for_subscribers(int n, Duration timeout) const {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (matched_subscribers() < n) {
      if (std::chrono::steady_clock::now() >= deadline) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return true;
  }
};

/// Counters of one subscriber.
struct SubscriberStats {
  std::uint64_t received = 0;         ///< samples taken from the middleware
  std::uint64_t rejected = 0;         ///< samples that failed validation (never delivered)
  std::uint64_t deadline_missed = 0;  ///< requested-deadline-missed events
  std::uint64_t callback_errors = 0;  ///< exceptions thrown by the message callback
  std::string last_problem;           ///< the last validation failure or callback error
};

/// Options of a subscriber.
template <class T>
struct SubscriberOptions {
  /// When set, every valid sample is passed to it on the middleware thread, and take() /
  /// wait_take() return nothing. Exceptions it throws are caught and counted.
  std::function<void(const T&)> on_message;
  /// Run dvpf::msg::validate() on every sample; invalid samples are counted and dropped.
  bool validate = true;
  /// Called with the problem text of each rejected sample (middleware thread).
  std::function<void(const std::string& problem)> on_rejected;
};

/// Receives messages of type T from one topic.
template <class T>
class Subscriber {
 public:
  virtual ~Subscriber() = default;
  /// The next valid sample, or nullopt when none is waiting. Never blocks.
  virtual std::optional<T> take() = 0;
  /// The next valid sample, waiting up to `timeout` for one to arrive.
  virtual std::optional<T> wait_take(Duration timeout) = 0;
  /// Number of matched publishers.
  virtual int matched_publishers() const = 0;
  virtual SubscriberStats stats() const = 0;

  /// Waits (polling every millisecond) until at least `n` publishers matched.
  bool wait_for_publishers(int n, Duration timeout) const {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (matched_publishers() < n) {
      if (std::chrono::steady_clock::now() >= deadline) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return true;
  }
};

// ---------------------------------------------------------------- backend interface

namespace detail {

/// Events a backend reader reports. Called on a middleware thread; must not throw.
struct ReaderHooks {
  std::function<void()> on_data;
  std::function<void()> on_deadline_missed;
};

/// A writer of the message type named by its MsgKind; write() gets a `const T*`.
class ErasedWriter {
 public:
  virtual ~ErasedWriter() = default;
  /// Returns false when the middleware refused the sample.
  virtual bool write(const void* msg) = 0;
  virtual int matched() const = 0;
};

/// A reader of the message type named by its MsgKind; take() fills a `T*`.
class ErasedReader {
 public:
  virtual ~ErasedReader() = default;
  /// Moves the next sample into *msg; false when none is waiting.
  virtual bool take(void* msg) = 0;
  virtual int matched() const = 0;
};

}  // namespace detail

/// A connection to one DDS domain (or the in-process bus) through one vendor.
class Participant {
 public:
  virtual ~Participant() = default;
  Participant() = default;
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  /// "cyclonedds", "fastdds" or "inprocess".
  virtual std::string vendor() const = 0;
  virtual int domain_id() const = 0;

  /// Creates a publisher. Throws TransportError when the middleware refuses (e.g. the topic
  /// exists with another type).
  template <msg::TopicType T>
  std::unique_ptr<Publisher<T>> create_publisher(const std::string& topic, const Qos& qos);

  /// Creates a subscriber. Throws TransportError when the middleware refuses.
  template <msg::TopicType T>
  std::unique_ptr<Subscriber<T>> create_subscriber(const std::string& topic, const Qos& qos,
                                                   SubscriberOptions<T> options = {});

  // ---- Raw access and discovery (raw.hpp): tools, record / replay. The in-process transport
  // has none (TransportError).

  /// A writer of serialized samples of `type_name` on `topic`. Throws TransportError.
  virtual std::unique_ptr<RawWriter> create_raw_writer(const std::string& topic,
                                                       const std::string& type_name,
                                                       const Qos& qos) {
    (void)topic, (void)type_name, (void)qos;
    throw TransportError(vendor() + ": raw writers are not supported");
  }
  /// A reader of serialized samples; `on_data` (optional) is called on a middleware thread
  /// when samples arrive. Throws TransportError.
  virtual std::unique_ptr<RawReader> create_raw_reader(const std::string& topic,
                                                       const std::string& type_name, const Qos& qos,
                                                       std::function<void()> on_data = {}) {
    (void)topic, (void)type_name, (void)qos, (void)on_data;
    throw TransportError(vendor() + ": raw readers are not supported");
  }
  /// Every writer and reader discovered so far (all participants of the domain).
  virtual std::vector<EndpointInfo> discovered_endpoints() const {
    throw TransportError(vendor() + ": discovery is not supported");
  }
  /// Decodes serialized bytes of a DVPF message of `kind` into *msg (a T of that kind) with
  /// the vendor's generated code. Throws TransportError for bytes that do not decode.
  virtual void decode_raw(msg::MsgKind kind, std::span<const std::uint8_t> bytes, void* msg) const {
    (void)kind, (void)bytes, (void)msg;
    throw TransportError(vendor() + ": raw decoding is not supported");
  }
  /// Serializes a DVPF message (a `const T*` of `kind`) as a raw sample's bytes.
  virtual std::vector<std::uint8_t> encode_raw(msg::MsgKind kind, const void* msg) const {
    (void)kind, (void)msg;
    throw TransportError(vendor() + ": raw encoding is not supported");
  }
  template <msg::TopicType T>
  T decode(std::span<const std::uint8_t> bytes) const {
    T m;
    decode_raw(msg::MsgTraits<T>::kind, bytes, &m);
    return m;
  }
  template <msg::TopicType T>
  std::vector<std::uint8_t> encode(const T& m) const {
    return encode_raw(msg::MsgTraits<T>::kind, &m);
  }

  // Backend interface (used by the templates above; not for node code).
  virtual std::unique_ptr<detail::ErasedWriter> create_writer(msg::MsgKind kind,
                                                              const std::string& topic,
                                                              const Qos& qos) = 0;
  virtual std::unique_ptr<detail::ErasedReader> create_reader(msg::MsgKind kind,
                                                              const std::string& topic,
                                                              const Qos& qos,
                                                              detail::ReaderHooks hooks) = 0;
};

// ---------------------------------------------------------------- typed implementations

namespace detail {

template <class T>
class TypedPublisher final : public Publisher<T> {
 public:
  explicit TypedPublisher(std::unique_ptr<ErasedWriter> w) : writer_(std::move(w)) {}
  bool publish(const T& m) override {
    if (writer_->write(&m)) return true;
    std::lock_guard lock(mutex_);
    ++failed_;
    return false;
  }
  int matched_subscribers() const override { return writer_->matched(); }
  std::uint64_t failed_publishes() const override {
    std::lock_guard lock(mutex_);
    return failed_;
  }

 private:
  std::unique_ptr<ErasedWriter> writer_;
  mutable std::mutex mutex_;
  std::uint64_t failed_ = 0;
};

template <class T>
class TypedSubscriber final : public Subscriber<T> {
 public:
  TypedSubscriber(Participant& p, const std::string& topic, const Qos& qos,
                  SubscriberOptions<T> options)
      : state_(std::make_shared<State>()) {
    state_->options = std::move(options);
    ReaderHooks hooks;
    hooks.on_data = [s = state_] { s->on_data(); };
    hooks.on_deadline_missed = [s = state_] {
      std::lock_guard lock(s->mutex);
      ++s->stats.deadline_missed;
    };
    reader_ = p.create_reader(msg::MsgTraits<T>::kind, topic, qos, std::move(hooks));
    {
      std::lock_guard lock(state_->drain_mutex);
      state_->reader = reader_.get();
    }
    state_->on_data();  // samples that arrived before `reader` was set
  }
  ~TypedSubscriber() override {
    {
      std::lock_guard lock(state_->drain_mutex);
      state_->reader = nullptr;
    }
    reader_.reset();
  }

  std::optional<T> take() override { return state_->take_valid(); }

  std::optional<T> wait_take(Duration timeout) override {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      std::uint64_t generation = 0;
      {
        std::lock_guard lock(state_->mutex);
        generation = state_->generation;
      }
      if (auto m = state_->take_valid()) return m;
      std::unique_lock lock(state_->mutex);
      if (!state_->cv.wait_until(lock, deadline,
                                 [&] { return state_->generation != generation; })) {
        lock.unlock();
        return state_->take_valid();
      }
    }
  }

  int matched_publishers() const override { return reader_->matched(); }

  SubscriberStats stats() const override {
    std::lock_guard lock(state_->mutex);
    return state_->stats;
  }

 private:
  struct State {
    std::mutex mutex;  // guards generation, stats
    std::condition_variable cv;
    std::uint64_t generation = 0;
    SubscriberStats stats;
    std::mutex drain_mutex;  // guards reader; serialises takes
    ErasedReader* reader = nullptr;
    SubscriberOptions<T> options;

    void reject(const std::string& problem) {
      {
        std::lock_guard lock(mutex);
        ++stats.rejected;
        stats.last_problem = problem;
      }
      if (options.on_rejected) {
        try {
          options.on_rejected(problem);
        } catch (...) {
          std::lock_guard lock(mutex);
          ++stats.callback_errors;
        }
      }
    }

    // Takes samples until a valid one is found.
    std::optional<T> take_valid() {
      std::lock_guard drain(drain_mutex);
      return take_valid_locked();
    }
    std::optional<T> take_valid_locked() {
      if (reader == nullptr) return std::nullopt;
      for (;;) {
        T m;
        if (!reader->take(&m)) return std::nullopt;
        {
          std::lock_guard lock(mutex);
          ++stats.received;
        }
        if (options.validate) {
          if (msg::Validation v = msg::validate(m); !v.ok) {
            reject(v.problem);
            continue;
          }
        }
        return m;
      }
    }

    void on_data() noexcept {
      if (options.on_message) {
        std::lock_guard drain(drain_mutex);
        while (auto m = take_valid_locked()) {
          try {
            options.on_message(*m);
          } catch (const std::exception& e) {
            std::lock_guard lock(mutex);
            ++stats.callback_errors;
            stats.last_problem = std::string("callback threw: ") + e.what();
          } catch (...) {
            std::lock_guard lock(mutex);
            ++stats.callback_errors;
            stats.last_problem = "callback threw a non-std exception";
          }
        }
        return;
      }
      {
        std::lock_guard lock(mutex);
        ++generation;
      }
      cv.notify_all();
    }
  };

  std::shared_ptr<State> state_;
  std::unique_ptr<ErasedReader> reader_;
};

}  // namespace detail

template <msg::TopicType T>
std::unique_ptr<Publisher<T>> Participant::create_publisher(const std::string& topic,
                                                            const Qos& qos) {
  return std::make_unique<detail::TypedPublisher<T>>(
      create_writer(msg::MsgTraits<T>::kind, topic, qos));
}

template <msg::TopicType T>
std::unique_ptr<Subscriber<T>> Participant::create_subscriber(const std::string& topic,
                                                              const Qos& qos,
                                                              SubscriberOptions<T> options) {
  return std::make_unique<detail::TypedSubscriber<T>>(*this, topic, qos, std::move(options));
}

}  // namespace dvpf::transport
