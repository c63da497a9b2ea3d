#include "dvpf/transport/inprocess.hpp"

#include <algorithm>
#include <deque>
#include <map>
#include <mutex>
#include <string>
#include <vector>

namespace dvpf::transport {
namespace {

struct ReaderCore {
  virtual ~ReaderCore() = default;
  /// Copies *msg (a const T*) into the queue.
  virtual void push(const void* msg) = 0;
  Qos qos;
  detail::ReaderHooks hooks;
};

template <class T>
struct TypedReaderCore final : ReaderCore {
  std::mutex mutex;
  std::deque<T> queue;

  void push(const void* msg) override {
    std::lock_guard lock(mutex);
    queue.push_back(*static_cast<const T*>(msg));
    while (queue.size() > static_cast<std::size_t>(std::max(1, qos.depth))) queue.pop_front();
  }
  bool take(T* out) {
    std::lock_guard lock(mutex);
    if (queue.empty()) return false;
    *out = std::move(queue.front());
    queue.pop_front();
    return true;
  }
};

struct WriterCore {
  virtual ~WriterCore() = default;
  /// Pushes the transient-local history into `reader`.
  virtual void replay(ReaderCore& reader) = 0;
  Qos qos;
};

struct Topic {
  msg::MsgKind kind{};
  std::vector<std::shared_ptr<ReaderCore>> readers;
  std::vector<WriterCore*> writers;
};

struct Bus {
  std::mutex mutex;
  std::map<std::string, Topic> topics;

  // Returns the topic, creating it; throws when it exists with another type. Locked.
  Topic& topic(const std::string& name, msg::MsgKind kind) {
    auto [it, inserted] = topics.try_emplace(name);
    if (inserted) {
      it->second.kind = kind;
    } else if (it->second.kind != kind) {
      throw TransportError("inprocess: topic '" + name + "' has type " +
                           msg::type_name(it->second.kind) + ", not " + msg::type_name(kind));
    }
    return it->second;
  }
  void erase_if_unused(const std::string& name) {
    auto it = topics.find(name);
    if (it != topics.end() && it->second.readers.empty() && it->second.writers.empty()) {
      topics.erase(it);
    }
  }
};

template <class T>
class InProcWriter final : public detail::ErasedWriter, public WriterCore {
 public:
  InProcWriter(std::shared_ptr<Bus> bus, std::string topic, const Qos& q)
      : bus_(std::move(bus)), topic_(std::move(topic)) {
    qos = q;
    std::lock_guard lock(bus_->mutex);
    bus_->topic(topic_, msg::MsgTraits<T>::kind).writers.push_back(this);
  }
  ~InProcWriter() override {
    std::lock_guard lock(bus_->mutex);
    auto& w = bus_->topics[topic_].writers;
    w.erase(std::remove(w.begin(), w.end(), static_cast<WriterCore*>(this)), w.end());
    bus_->erase_if_unused(topic_);
  }

  bool write(const void* m) override {
    const T& sample = *static_cast<const T*>(m);
    std::vector<std::shared_ptr<ReaderCore>> targets;
    {
      std::lock_guard lock(bus_->mutex);
      if (qos.durability == Durability::kTransientLocal) {
        history_.push_back(sample);
        while (history_.size() > static_cast<std::size_t>(std::max(1, qos.depth))) {
          history_.pop_front();
        }
      }
      targets = bus_->topics[topic_].readers;
      for (auto& r : targets) r->push(&sample);
    }
    for (auto& r : targets) {
      if (r->hooks.on_data) r->hooks.on_data();
    }
    return true;
  }

  int matched() const override {
    std::lock_guard lock(bus_->mutex);
    auto it = bus_->topics.find(topic_);
    return it == bus_->topics.end() ? 0 : static_cast<int>(it->second.readers.size());
  }

  void replay(ReaderCore& reader) override {  // bus locked by the caller
    for (const T& h : history_) reader.push(&h);
  }

 private:
  std::shared_ptr<Bus> bus_;
  std::string topic_;
  std::deque<T> history_;
};

template <class T>
class InProcReader final : public detail::ErasedReader {
 public:
  InProcReader(std::shared_ptr<Bus> bus, std::string topic, const Qos& q, detail::ReaderHooks hooks)
      : bus_(std::move(bus)),
        topic_(std::move(topic)),
        core_(std::make_shared<TypedReaderCore<T>>()) {
    core_->qos = q;
    core_->hooks = std::move(hooks);
    bool replayed = false;
    {
      std::lock_guard lock(bus_->mutex);
      Topic& t = bus_->topic(topic_, msg::MsgTraits<T>::kind);
      t.readers.push_back(core_);
      if (q.durability == Durability::kTransientLocal) {
        for (WriterCore* w : t.writers) {
          if (w->qos.durability == Durability::kTransientLocal) {
            w->replay(*core_);
            replayed = true;
          }
        }
      }
    }
    if (replayed && core_->hooks.on_data) core_->hooks.on_data();
  }
  ~InProcReader() override {
    std::lock_guard lock(bus_->mutex);
    auto& r = bus_->topics[topic_].readers;
    r.erase(std::remove(r.begin(), r.end(), core_), r.end());
    bus_->erase_if_unused(topic_);
  }

  bool take(void* m) override { return core_->take(static_cast<T*>(m)); }

  int matched() const override {
    std::lock_guard lock(bus_->mutex);
    auto it = bus_->topics.find(topic_);
    return it == bus_->topics.end() ? 0 : static_cast<int>(it->second.writers.size());
  }

 private:
  std::shared_ptr<Bus> bus_;
  std::string topic_;
  std::shared_ptr<TypedReaderCore<T>> core_;
};

class InProcParticipant final : public Participant {
 public:
  InProcParticipant(std::shared_ptr<Bus> bus, int domain_id)
      : bus_(std::move(bus)), domain_id_(domain_id) {}
  std::string vendor() const override { return "inprocess"; }
  int domain_id() const override { return domain_id_; }

  std::unique_ptr<detail::ErasedWriter> create_writer(msg::MsgKind kind, const std::string& topic,
                                                      const Qos& qos) override {
    return msg::visit_kind(kind, [&](auto t) -> std::unique_ptr<detail::ErasedWriter> {
      using T = typename decltype(t)::type;
      return std::make_unique<InProcWriter<T>>(bus_, topic, qos);
    });
  }
  std::unique_ptr<detail::ErasedReader> create_reader(msg::MsgKind kind, const std::string& topic,
                                                      const Qos& qos,
                                                      detail::ReaderHooks hooks) override {
    return msg::visit_kind(kind, [&](auto t) -> std::unique_ptr<detail::ErasedReader> {
      using T = typename decltype(t)::type;
      return std::make_unique<InProcReader<T>>(bus_, topic, qos, std::move(hooks));
    });
  }

 private:
  std::shared_ptr<Bus> bus_;
  int domain_id_;
};

}  // namespace

std::unique_ptr<Participant> make_inprocess_participant(int domain_id) {
  static std::mutex mutex;
  static std::map<int, std::weak_ptr<Bus>> buses;
  std::lock_guard lock(mutex);
  std::shared_ptr<Bus> bus = buses[domain_id].lock();
  if (!bus) {
    bus = std::make_shared<Bus>();
    buses[domain_id] = bus;
  }
  return std::make_unique<InProcParticipant>(std::move(bus), domain_id);
}

}  // namespace dvpf::transport
