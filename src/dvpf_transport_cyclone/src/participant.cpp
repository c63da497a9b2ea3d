#include <dds/dds.h>

#include <cstdlib>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "convert.hpp"
#include "dvpf/transport/cyclone.hpp"
#include "dvpf/transport/error.hpp"

namespace dvpf::transport::cyclone {
namespace {

std::string rc_text(dds_return_t rc) {
  return std::string(dds_strretcode(rc)) + " (" + std::to_string(rc) + ")";
}

[[noreturn]] void fail(const std::string& call, const std::string& topic, dds_return_t rc) {
  throw TransportError("cyclonedds: " + call + (topic.empty() ? "" : " on topic '" + topic + "'") +
                       " failed: " + rc_text(rc));
}

// Domains this backend created with the tuned configuration, reference-counted by
// participant, so the last participant of a domain deletes it.
class Domains {
 public:
  static Domains& instance() {
    static Domains d;
    return d;
  }
  void acquire(int id) {
    std::lock_guard lock(mutex_);
    auto& e = entries_[id];
    if (e.refs++ > 0) return;
    const dds_entity_t d =
        dds_create_domain(static_cast<dds_domainid_t>(id), default_config().c_str());
    // PRECONDITION_NOT_MET: the domain already exists (created outside this backend); use it.
    if (d < 0 && d != DDS_RETCODE_PRECONDITION_NOT_MET) {
      e.refs = 0;
      fail("dds_create_domain(" + std::to_string(id) + ")", "", d);
    }
    e.handle = d > 0 ? d : 0;
  }
  void release(int id) {
    std::lock_guard lock(mutex_);
    auto it = entries_.find(id);
    if (it == entries_.end() || --it->second.refs > 0) return;
    if (it->second.handle > 0) dds_delete(it->second.handle);
    entries_.erase(it);
  }

 private:
  struct Entry {
    dds_entity_t handle = 0;
    int refs = 0;
  };
  std::mutex mutex_;
  std::map<int, Entry> entries_;
};

// RAII for a dds_qos_t.
struct QosPtr {
  dds_qos_t* q;
  explicit QosPtr(const Qos& qos) : q(dds_create_qos()) {
    dds_qset_reliability(q,
                         qos.reliability == Reliability::kReliable ? DDS_RELIABILITY_RELIABLE
                                                                   : DDS_RELIABILITY_BEST_EFFORT,
                         DDS_MSECS(500));
    dds_qset_durability(q, qos.durability == Durability::kTransientLocal
                               ? DDS_DURABILITY_TRANSIENT_LOCAL
                               : DDS_DURABILITY_VOLATILE);
    dds_qset_history(q, DDS_HISTORY_KEEP_LAST, std::max(1, qos.depth));
    if (qos.deadline > Duration::zero()) dds_qset_deadline(q, qos.deadline.count());
  }
  ~QosPtr() { dds_delete_qos(q); }
  QosPtr(const QosPtr&) = delete;
  QosPtr& operator=(const QosPtr&) = delete;
};

template <class T>
dds_entity_t create_topic(dds_entity_t participant, const std::string& topic) {
  const dds_entity_t t =
      dds_create_topic(participant, CType<T>::descriptor(), topic.c_str(), nullptr, nullptr);
  if (t < 0) fail(std::string("dds_create_topic(") + msg::MsgTraits<T>::name + ")", topic, t);
  return t;
}

template <class T>
class Writer final : public detail::ErasedWriter {
 public:
  Writer(dds_entity_t participant, const std::string& topic, const Qos& qos)
      : topic_(create_topic<T>(participant, topic)) {
    QosPtr q(qos);
    writer_ = dds_create_writer(participant, topic_, q.q, nullptr);
    if (writer_ < 0) {
      dds_delete(topic_);
      fail("dds_create_writer", topic, writer_);
    }
  }
  ~Writer() override {
    dds_delete(writer_);
    dds_delete(topic_);
  }
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  bool write(const void* m) override {
    Arena arena;
    typename CType<T>::type sample{};
    to_c(*static_cast<const T*>(m), sample, arena);
    return dds_write(writer_, &sample) >= 0;
  }
  int matched() const override {
    dds_publication_matched_status_t st{};
    if (dds_get_publication_matched_status(writer_, &st) < 0) return 0;
    return static_cast<int>(st.current_count);
  }

 private:
  dds_entity_t topic_;
  dds_entity_t writer_ = 0;
};

template <class T>
class Reader final : public detail::ErasedReader {
 public:
  Reader(dds_entity_t participant, const std::string& topic, const Qos& qos,
         detail::ReaderHooks hooks)
      : hooks_(std::make_unique<detail::ReaderHooks>(std::move(hooks))),
        topic_(create_topic<T>(participant, topic)) {
    QosPtr q(qos);
    dds_listener_t* l = dds_create_listener(hooks_.get());
    dds_lset_data_available(l, &Reader::on_data);
    dds_lset_requested_deadline_missed(l, &Reader::on_deadline);
    reader_ = dds_create_reader(participant, topic_, q.q, l);
    dds_delete_listener(l);
    if (reader_ < 0) {
      dds_delete(topic_);
      fail("dds_create_reader", topic, reader_);
    }
  }
  // dds_delete waits for listener calls in progress, so hooks_ outlives them.
  ~Reader() override {
    dds_delete(reader_);
    dds_delete(topic_);
  }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  bool take(void* out) override {
    for (;;) {
      void* samples[1] = {nullptr};
      dds_sample_info_t info{};
      const dds_return_t n = dds_take(reader_, samples, &info, 1, 1);
      if (n <= 0) return false;
      const bool valid = info.valid_data;
      if (valid)
        from_c(*static_cast<const typename CType<T>::type*>(samples[0]), *static_cast<T*>(out));
      dds_return_loan(reader_, samples, n);
      if (valid) return true;
    }
  }
  int matched() const override {
    dds_subscription_matched_status_t st{};
    if (dds_get_subscription_matched_status(reader_, &st) < 0) return 0;
    return static_cast<int>(st.current_count);
  }

 private:
  static void on_data(dds_entity_t, void* arg) {
    auto* h = static_cast<detail::ReaderHooks*>(arg);
    if (h->on_data) h->on_data();
  }
  static void on_deadline(dds_entity_t, const dds_requested_deadline_missed_status_t, void* arg) {
    auto* h = static_cast<detail::ReaderHooks*>(arg);
    if (h->on_deadline_missed) h->on_deadline_missed();
  }

  std::unique_ptr<detail::ReaderHooks> hooks_;
  dds_entity_t topic_;
  dds_entity_t reader_ = 0;
};

class CycloneParticipant final : public Participant {
 public:
  explicit CycloneParticipant(const ParticipantOptions& o) : domain_id_(o.domain_id) {
    Domains::instance().acquire(domain_id_);
    dds_qos_t* q = dds_create_qos();
    dds_qset_entity_name(q, o.name.c_str());
    participant_ = dds_create_participant(static_cast<dds_domainid_t>(domain_id_), q, nullptr);
    dds_delete_qos(q);
    if (participant_ < 0) {
      Domains::instance().release(domain_id_);
      fail("dds_create_participant(domain " + std::to_string(domain_id_) + ")", "", participant_);
    }
  }
  ~CycloneParticipant() override {
    dds_delete(participant_);
    Domains::instance().release(domain_id_);
  }

  std::string vendor() const override { return "cyclonedds"; }
  int domain_id() const override { return domain_id_; }

  std::unique_ptr<detail::ErasedWriter> create_writer(msg::MsgKind kind, const std::string& topic,
                                                      const Qos& qos) override {
    return msg::visit_kind(kind, [&](auto t) -> std::unique_ptr<detail::ErasedWriter> {
      return std::make_unique<Writer<typename decltype(t)::type>>(participant_, topic, qos);
    });
  }
  std::unique_ptr<detail::ErasedReader> create_reader(msg::MsgKind kind, const std::string& topic,
                                                      const Qos& qos,
                                                      detail::ReaderHooks hooks) override {
    return msg::visit_kind(kind, [&](auto t) -> std::unique_ptr<detail::ErasedReader> {
      return std::make_unique<Reader<typename decltype(t)::type>>(participant_, topic, qos,
                                                                  std::move(hooks));
    });
  }

 private:
  int domain_id_;
  dds_entity_t participant_ = 0;
};

}  // namespace

std::string default_config() {
  std::string c =
      "<CycloneDDS><Domain id=\"any\">"
      "<General><MaxMessageSize>65500B</MaxMessageSize><FragmentSize>62000B</FragmentSize>"
      "</General>"
      "<Internal><SocketReceiveBufferSize min=\"default\" max=\"4MB\"/>"
      "<SocketSendBufferSize min=\"default\" max=\"4MB\"/>"
      "<Watermarks><WhcHigh>16MB</WhcHigh></Watermarks></Internal>"
      "</Domain></CycloneDDS>";
  if (const char* uri = std::getenv("CYCLONEDDS_URI"); uri != nullptr && *uri != '\0') {
    c += ",";
    c += uri;
  }
  return c;
}

std::unique_ptr<Participant> make_participant(const ParticipantOptions& options) {
  return std::make_unique<CycloneParticipant>(options);
}

}  // namespace dvpf::transport::cyclone
