#include <dds/dds.h>
#include <dds/ddsi/ddsi_serdata.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "convert.hpp"
#include "dvpf/msg/cdr.hpp"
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

// Owns one Cyclone entity (a handle > 0) and deletes it, with its children, when the owner
// goes: every error path of a constructor releases what it had created by unwinding.
class Entity {
 public:
  Entity() = default;
  // Takes a handle returned by a dds_create_* call; a negative one is the call's error.
  Entity(dds_entity_t handle, const std::string& call, const std::string& topic) {
    if (handle < 0) fail(call, topic, handle);
    handle_ = handle;
  }
  ~Entity() { reset(); }
  Entity(Entity&& other) noexcept : handle_(std::exchange(other.handle_, 0)) {}
  Entity& operator=(Entity&& other) noexcept {
    if (this != &other) {
      reset();
      handle_ = std::exchange(other.handle_, 0);
    }
    return *this;
  }
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;

  dds_entity_t get() const { return handle_; }
  explicit operator bool() const { return handle_ > 0; }
  void reset() {
    if (handle_ > 0) dds_delete(handle_);
    handle_ = 0;
  }

 private:
  dds_entity_t handle_ = 0;
};

struct ListenerDeleter {
  void operator()(dds_listener_t* l) const { dds_delete_listener(l); }
};
using ListenerPtr = std::unique_ptr<dds_listener_t, ListenerDeleter>;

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

// One participant's reference to its domain (Domains::acquire / release).
class DomainRef {
 public:
  explicit DomainRef(int id) : id_(id) { Domains::instance().acquire(id_); }
  ~DomainRef() { Domains::instance().release(id_); }
  DomainRef(const DomainRef&) = delete;
  DomainRef& operator=(const DomainRef&) = delete;
  int id() const { return id_; }

 private:
  int id_;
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
Entity create_topic(dds_entity_t participant, const std::string& topic) {
  return Entity(
      dds_create_topic(participant, CType<T>::descriptor(), topic.c_str(), nullptr, nullptr),
      std::string("dds_create_topic(") + msg::MsgTraits<T>::name + ")", topic);
}

// A reader of `topic_entity` whose data-available (and, with `on_deadline`, deadline-missed)
// callbacks get `arg`.
Entity create_reader(dds_entity_t participant, const Entity& topic_entity, const Qos& qos,
                     void* arg, void (*on_data)(dds_entity_t, void*),
                     void (*on_deadline)(dds_entity_t, const dds_requested_deadline_missed_status_t,
                                         void*),
                     const std::string& call, const std::string& topic) {
  QosPtr q(qos);
  ListenerPtr l(dds_create_listener(arg));
  dds_lset_data_available(l.get(), on_data);
  if (on_deadline != nullptr) dds_lset_requested_deadline_missed(l.get(), on_deadline);
  return Entity(dds_create_reader(participant, topic_entity.get(), q.q, l.get()), call, topic);
}

int matched_readers(const Entity& writer) {
  dds_publication_matched_status_t st{};
  if (dds_get_publication_matched_status(writer.get(), &st) < 0) return 0;
  return static_cast<int>(st.current_count);
}

int matched_writers(const Entity& reader) {
  dds_subscription_matched_status_t st{};
  if (dds_get_subscription_matched_status(reader.get(), &st) < 0) return 0;
  return static_cast<int>(st.current_count);
}

template <class T>
class Writer final : public detail::ErasedWriter {
 public:
  Writer(dds_entity_t participant, const std::string& topic, const Qos& qos)
      : topic_(create_topic<T>(participant, topic)),
        writer_(dds_create_writer(participant, topic_.get(), QosPtr(qos).q, nullptr),
                "dds_create_writer", topic) {}

  bool write(const void* m) override {
    Arena arena;
    typename CType<T>::type sample{};
    to_c(*static_cast<const T*>(m), sample, arena);
    return dds_write(writer_.get(), &sample) >= 0;
  }
  int matched() const override { return matched_readers(writer_); }
  bool wait_for_acks(Duration timeout) {
    return dds_wait_for_acks(writer_.get(), static_cast<dds_duration_t>(timeout.count())) ==
           DDS_RETCODE_OK;
  }

 private:
  Entity topic_;
  Entity writer_;  // declared last: deleted first
};

template <class T>
class Reader final : public detail::ErasedReader {
 public:
  Reader(dds_entity_t participant, const std::string& topic, const Qos& qos,
         detail::ReaderHooks hooks)
      : hooks_(std::make_unique<detail::ReaderHooks>(std::move(hooks))),
        topic_(create_topic<T>(participant, topic)),
        reader_(create_reader(participant, topic_, qos, hooks_.get(), &Reader::on_data,
                              &Reader::on_deadline, "dds_create_reader", topic)) {}

  bool take(void* out) override {
    for (;;) {
      void* samples[1] = {nullptr};
      dds_sample_info_t info{};
      const dds_return_t n = dds_take(reader_.get(), samples, &info, 1, 1);
      if (n <= 0) return false;
      const bool valid = info.valid_data;
      if (valid)
        from_c(*static_cast<const typename CType<T>::type*>(samples[0]), *static_cast<T*>(out));
      dds_return_loan(reader_.get(), samples, n);
      if (valid) return true;
    }
  }
  int matched() const override { return matched_writers(reader_); }

 private:
  static void on_data(dds_entity_t, void* arg) {
    auto* h = static_cast<detail::ReaderHooks*>(arg);
    if (h->on_data) h->on_data();
  }
  static void on_deadline(dds_entity_t, const dds_requested_deadline_missed_status_t, void* arg) {
    auto* h = static_cast<detail::ReaderHooks*>(arg);
    if (h->on_deadline_missed) h->on_deadline_missed();
  }

  // Destroyed in reverse order: dds_delete(reader_) waits for listener calls in progress, so
  // hooks_ outlives them.
  std::unique_ptr<detail::ReaderHooks> hooks_;
  Entity topic_;
  Entity reader_;
};

std::string hex_guid(const dds_guid_t& g) {
  char buf[40];
  const auto* v = g.v;
  std::snprintf(buf, sizeof(buf),
                "%02x%02x%02x%02x.%02x%02x%02x%02x.%02x%02x%02x%02x.%02x%02x%02x%02x", v[0], v[1],
                v[2], v[3], v[4], v[5], v[6], v[7], v[8], v[9], v[10], v[11], v[12], v[13], v[14],
                v[15]);
  return buf;
}

// The vendor from a GUID prefix: both vendors start it with their RTPS vendor id.
std::string vendor_of_prefix(const dds_guid_t& g) {
  if (g.v[0] == 0x01 && g.v[1] == 0x10) return "cyclonedds";
  if (g.v[0] == 0x01 && g.v[1] == 0x0f) return "fastdds";
  char buf[24];
  std::snprintf(buf, sizeof(buf), "vendor 0x%02x%02x", g.v[0], g.v[1]);
  return buf;
}

Qos qos_of(const dds_qos_t* q) {
  Qos out;
  out.depth = -1;
  if (q == nullptr) return out;
  dds_reliability_kind_t rel = DDS_RELIABILITY_BEST_EFFORT;
  dds_duration_t blocking = 0;
  if (dds_qget_reliability(q, &rel, &blocking)) {
    out.reliability =
        rel == DDS_RELIABILITY_RELIABLE ? Reliability::kReliable : Reliability::kBestEffort;
  }
  dds_durability_kind_t dur = DDS_DURABILITY_VOLATILE;
  if (dds_qget_durability(q, &dur)) {
    out.durability =
        dur == DDS_DURABILITY_VOLATILE ? Durability::kVolatile : Durability::kTransientLocal;
  }
  dds_duration_t deadline = DDS_INFINITY;
  if (dds_qget_deadline(q, &deadline) && deadline != DDS_INFINITY) {
    out.deadline = Duration(deadline);
  }
  return out;
}

std::int64_t system_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

// Raw reader: a reader of the compiled type whose samples are taken serialized (dds_takecdr),
// so the bytes are exactly those received.
class RawReaderImpl final : public RawReader {
 public:
  RawReaderImpl(dds_entity_t participant, const std::string& topic, msg::MsgKind kind,
                const Qos& qos, std::function<void()> on_data)
      : on_data_(std::make_unique<std::function<void()>>(std::move(on_data))),
        topic_(msg::visit_kind(
            kind,
            [&](auto t) { return create_topic<typename decltype(t)::type>(participant, topic); })),
        reader_(create_reader(participant, topic_, qos, on_data_.get(), &RawReaderImpl::on_data,
                              nullptr, "dds_create_reader(raw)", topic)) {}

  std::optional<RawSample> take() override {
    for (;;) {
      struct ddsi_serdata* sd = nullptr;
      dds_sample_info_t info{};
      const dds_return_t n = dds_takecdr(reader_.get(), &sd, 1, &info, DDS_ANY_STATE);
      if (n <= 0) return std::nullopt;
      if (!info.valid_data) {
        ddsi_serdata_unref(sd);
        continue;
      }
      RawSample s;
      s.bytes.resize(ddsi_serdata_size(sd));
      ddsi_serdata_to_ser(sd, 0, s.bytes.size(), s.bytes.data());
      ddsi_serdata_unref(sd);
      s.source_timestamp_ns = info.source_timestamp;
      s.received_ns = system_now_ns();
      return s;
    }
  }
  int matched() const override { return matched_writers(reader_); }

 private:
  static void on_data(dds_entity_t, void* arg) {
    auto* f = static_cast<std::function<void()>*>(arg);
    if (*f) (*f)();
  }
  std::unique_ptr<std::function<void()>> on_data_;  // outlives reader_ (declared before it)
  Entity topic_;
  Entity reader_;
};

// Raw writer: the bytes are decoded with the neutral CDR codec (msg/cdr.hpp, checked against
// idlc's serializer in the tests) and written with the compiled type, which serializes them
// back to the same CDR.
template <class T>
class RawWriterImpl final : public RawWriter {
 public:
  RawWriterImpl(dds_entity_t participant, const std::string& topic, const Qos& qos)
      : writer_(participant, topic, qos) {}
  bool write(std::span<const std::uint8_t> bytes) override {
    T m;
    try {
      m = msg::cdr::decode<T>(bytes);
    } catch (const msg::cdr::DecodeError&) {
      return false;
    }
    return writer_.write(&m);
  }
  int matched() const override { return writer_.matched(); }
  bool wait_for_acknowledgments(Duration timeout) override {
    return writer_.wait_for_acks(timeout);
  }

 private:
  Writer<T> writer_;
};

class CycloneParticipant final : public Participant {
 public:
  explicit CycloneParticipant(const ParticipantOptions& o)
      : domain_(o.domain_id), participant_(create_participant(o)) {}

  std::string vendor() const override { return "cyclonedds"; }
  int domain_id() const override { return domain_.id(); }

  std::unique_ptr<detail::ErasedWriter> create_writer(msg::MsgKind kind, const std::string& topic,
                                                      const Qos& qos) override {
    return msg::visit_kind(kind, [&](auto t) -> std::unique_ptr<detail::ErasedWriter> {
      return std::make_unique<Writer<typename decltype(t)::type>>(participant_.get(), topic, qos);
    });
  }
  std::unique_ptr<detail::ErasedReader> create_reader(msg::MsgKind kind, const std::string& topic,
                                                      const Qos& qos,
                                                      detail::ReaderHooks hooks) override {
    return msg::visit_kind(kind, [&](auto t) -> std::unique_ptr<detail::ErasedReader> {
      return std::make_unique<Reader<typename decltype(t)::type>>(participant_.get(), topic, qos,
                                                                  std::move(hooks));
    });
  }

  std::unique_ptr<RawWriter> create_raw_writer(const std::string& topic, const std::string& type,
                                               const Qos& qos) override {
    const auto kind = kind_of_type_name(type);
    if (!kind) throw TransportError("cyclonedds: raw writer: '" + type + "' is not a DVPF type");
    return msg::visit_kind(*kind, [&](auto t) -> std::unique_ptr<RawWriter> {
      return std::make_unique<RawWriterImpl<typename decltype(t)::type>>(participant_.get(), topic,
                                                                         qos);
    });
  }
  std::unique_ptr<RawReader> create_raw_reader(const std::string& topic, const std::string& type,
                                               const Qos& qos,
                                               std::function<void()> on_data) override {
    const auto kind = kind_of_type_name(type);
    if (!kind) throw TransportError("cyclonedds: raw reader: '" + type + "' is not a DVPF type");
    return std::make_unique<RawReaderImpl>(participant_.get(), topic, *kind, qos,
                                           std::move(on_data));
  }

  std::vector<EndpointInfo> discovered_endpoints() const override {
    std::lock_guard lock(discovery_mutex_);
    if (!publications_) {
      Entity publications(dds_create_reader(participant_.get(), DDS_BUILTIN_TOPIC_DCPSPUBLICATION,
                                            nullptr, nullptr),
                          "dds_create_reader(builtin publications)", "");
      subscriptions_ =
          Entity(dds_create_reader(participant_.get(), DDS_BUILTIN_TOPIC_DCPSSUBSCRIPTION, nullptr,
                                   nullptr),
                 "dds_create_reader(builtin subscriptions)", "");
      publications_ = std::move(publications);
    }
    std::vector<EndpointInfo> out;
    read_builtin(publications_.get(), true, out);
    read_builtin(subscriptions_.get(), false, out);
    return out;
  }

 private:
  static void read_builtin(dds_entity_t reader, bool writers, std::vector<EndpointInfo>& out) {
    constexpr int kBatch = 256;
    void* samples[kBatch] = {};
    dds_sample_info_t infos[kBatch];
    // dds_read keeps the samples: every call sees all endpoints alive now.
    const dds_return_t n = dds_read(reader, samples, infos, kBatch, kBatch);
    for (dds_return_t i = 0; i < n; ++i) {
      if (!infos[i].valid_data || infos[i].instance_state != DDS_IST_ALIVE) continue;
      const auto* e = static_cast<const dds_builtintopic_endpoint_t*>(samples[i]);
      EndpointInfo info;
      info.topic = e->topic_name != nullptr ? e->topic_name : "";
      info.type_name = e->type_name != nullptr ? e->type_name : "";
      info.is_writer = writers;
      info.qos = qos_of(e->qos);
      info.guid = hex_guid(e->key);
      info.participant_guid = hex_guid(e->participant_key);
      info.vendor = vendor_of_prefix(e->participant_key);
      out.push_back(std::move(info));
    }
    if (n > 0) dds_return_loan(reader, samples, n);
  }

  static Entity create_participant(const ParticipantOptions& o) {
    dds_qos_t* q = dds_create_qos();
    dds_qset_entity_name(q, o.name.c_str());
    const dds_entity_t p =
        dds_create_participant(static_cast<dds_domainid_t>(o.domain_id), q, nullptr);
    dds_delete_qos(q);
    return Entity(p, "dds_create_participant(domain " + std::to_string(o.domain_id) + ")", "");
  }

  // Destroyed in reverse order: the builtin readers, the participant, then the domain.
  DomainRef domain_;
  Entity participant_;
  mutable std::mutex discovery_mutex_;
  mutable Entity publications_;
  mutable Entity subscriptions_;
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
