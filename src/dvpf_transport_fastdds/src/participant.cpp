#include <fastdds/rtps/builtin/data/ParticipantProxyData.h>
#include <fastdds/rtps/builtin/data/ReaderProxyData.h>
#include <fastdds/rtps/builtin/data/WriterProxyData.h>
#include <fastdds/rtps/participant/ParticipantDiscoveryInfo.h>
#include <fastdds/rtps/reader/ReaderDiscoveryInfo.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/writer/WriterDiscoveryInfo.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "convert.hpp"
#include "dvpf/transport/error.hpp"
#include "dvpf/transport/fastdds.hpp"

namespace dvpf::transport::fastdds {
namespace {

namespace dds = eprosima::fastdds::dds;

[[noreturn]] void fail(const std::string& what, const std::string& topic) {
  throw TransportError("fastdds: " + what + (topic.empty() ? "" : " on topic '" + topic + "'") +
                       " failed");
}

eprosima::fastrtps::Duration_t to_duration(Duration d) {
  const auto ns = d.count();
  return eprosima::fastrtps::Duration_t(static_cast<std::int32_t>(ns / 1000000000),
                                        static_cast<std::uint32_t>(ns % 1000000000));
}

template <class Q>
void apply(const Qos& qos, Q& q) {
  q.reliability().kind = qos.reliability == Reliability::kReliable
                             ? dds::RELIABLE_RELIABILITY_QOS
                             : dds::BEST_EFFORT_RELIABILITY_QOS;
  q.durability().kind = qos.durability == Durability::kTransientLocal
                            ? dds::TRANSIENT_LOCAL_DURABILITY_QOS
                            : dds::VOLATILE_DURABILITY_QOS;
  q.history().kind = dds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = std::max(1, qos.depth);
  if (qos.deadline > Duration::zero()) q.deadline().period = to_duration(qos.deadline);
  q.endpoint().history_memory_policy =
      eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
}

namespace rtps = eprosima::fastrtps::rtps;

std::string hex_guid(const rtps::GUID_t& g) {
  char buf[40];
  const auto& p = g.guidPrefix.value;
  const auto& e = g.entityId.value;
  std::snprintf(
      buf, sizeof(buf), "%02x%02x%02x%02x.%02x%02x%02x%02x.%02x%02x%02x%02x.%02x%02x%02x%02x", p[0],
      p[1], p[2], p[3], p[4], p[5], p[6], p[7], p[8], p[9], p[10], p[11], e[0], e[1], e[2], e[3]);
  return buf;
}

std::string vendor_name(const rtps::VendorId_t& v) {
  if (v[0] == 0x01 && v[1] == 0x10) return "cyclonedds";
  if (v[0] == 0x01 && v[1] == 0x0f) return "fastdds";
  char buf[24];
  std::snprintf(buf, sizeof(buf), "vendor 0x%02x%02x", v[0], v[1]);
  return buf;
}

Duration from_duration(const eprosima::fastrtps::Duration_t& d) {
  if (d == eprosima::fastrtps::c_TimeInfinite) return Duration::zero();
  return std::chrono::seconds(d.seconds) + std::chrono::nanoseconds(d.nanosec);
}

template <class Q>
Qos qos_of(const Q& q) {
  Qos out;
  out.reliability = q.m_reliability.kind == dds::RELIABLE_RELIABILITY_QOS
                        ? Reliability::kReliable
                        : Reliability::kBestEffort;
  out.durability = q.m_durability.kind == dds::TRANSIENT_LOCAL_DURABILITY_QOS ||
                           q.m_durability.kind == dds::TRANSIENT_DURABILITY_QOS ||
                           q.m_durability.kind == dds::PERSISTENT_DURABILITY_QOS
                       ? Durability::kTransientLocal
                       : Durability::kVolatile;
  out.depth = -1;  // not carried by discovery
  out.deadline = from_duration(q.m_deadline.period);
  return out;
}

// Records every writer and reader this participant discovers (from participant creation on,
// so nothing announced early is missed).
class DiscoveryListener final : public dds::DomainParticipantListener {
 public:
  void on_participant_discovery(dds::DomainParticipant*,
                                rtps::ParticipantDiscoveryInfo&& info) override {
    std::lock_guard lock(mutex_);
    const std::string key = hex_guid(info.info.m_guid);
    if (info.status == rtps::ParticipantDiscoveryInfo::REMOVED_PARTICIPANT ||
        info.status == rtps::ParticipantDiscoveryInfo::DROPPED_PARTICIPANT) {
      vendors_.erase(key);
    } else {
      vendors_[key] = vendor_name(info.info.m_VendorId);
    }
  }
  void on_publisher_discovery(dds::DomainParticipant*, rtps::WriterDiscoveryInfo&& info) override {
    const bool gone = info.status == rtps::WriterDiscoveryInfo::REMOVED_WRITER;
    record(true, info.info.guid(), info.info.topicName().to_string(),
           info.info.typeName().to_string(), qos_of(info.info.m_qos), gone);
  }
  void on_subscriber_discovery(dds::DomainParticipant*, rtps::ReaderDiscoveryInfo&& info) override {
    const bool gone = info.status == rtps::ReaderDiscoveryInfo::REMOVED_READER;
    record(false, info.info.guid(), info.info.topicName().to_string(),
           info.info.typeName().to_string(), qos_of(info.info.m_qos), gone);
  }
  std::vector<EndpointInfo> endpoints() const {
    std::lock_guard lock(mutex_);
    std::vector<EndpointInfo> out;
    for (const auto& [guid, e] : endpoints_) {
      EndpointInfo i = e;
      const auto v = vendors_.find(i.participant_guid);
      if (v != vendors_.end()) i.vendor = v->second;
      out.push_back(std::move(i));
    }
    return out;
  }

 private:
  void record(bool writer, const rtps::GUID_t& guid, std::string topic, std::string type,
              const Qos& qos, bool gone) {
    std::lock_guard lock(mutex_);
    const std::string key = hex_guid(guid);
    if (gone) {
      endpoints_.erase(key);
      return;
    }
    EndpointInfo& e = endpoints_[key];
    e.topic = std::move(topic);
    e.type_name = std::move(type);
    e.is_writer = writer;
    e.qos = qos;
    e.guid = key;
    rtps::GUID_t pp(guid.guidPrefix, rtps::c_EntityId_RTPSParticipant);
    e.participant_guid = hex_guid(pp);
    // The RTPS vendor id of the participant when its announcement was seen; until then the
    // GUID prefix (both vendors start it with their vendor id).
    e.vendor = vendor_name({guid.guidPrefix.value[0], guid.guidPrefix.value[1]});
  }
  mutable std::mutex mutex_;
  std::map<std::string, EndpointInfo> endpoints_;
  std::map<std::string, std::string> vendors_;
};

// A raw sample as the opaque type's data: the serialized bytes.
struct RawBuffer {
  std::vector<std::uint8_t> bytes;
};

// Any type by name: samples are the serialized payload (encapsulation header included), copied
// in and out, never decoded. Keyless.
class OpaqueType final : public dds::TopicDataType {
 public:
  explicit OpaqueType(const std::string& name) {
    setName(name.c_str());
    m_typeSize = 64 * 1024;  // initial payload size; REALLOC memory mode grows it
    m_isGetKeyDefined = false;
  }
  bool serialize(void* data, rtps::SerializedPayload_t* payload) override {
    const auto& b = static_cast<RawBuffer*>(data)->bytes;
    if (b.size() < 4) return false;
    if (payload->max_size < b.size()) payload->reserve(static_cast<std::uint32_t>(b.size()));
    std::memcpy(payload->data, b.data(), b.size());
    payload->length = static_cast<std::uint32_t>(b.size());
    payload->encapsulation = b[1] == 0x00 ? CDR_BE : CDR_LE;
    return true;
  }
  bool deserialize(rtps::SerializedPayload_t* payload, void* data) override {
    auto& b = static_cast<RawBuffer*>(data)->bytes;
    b.assign(payload->data, payload->data + payload->length);
    return true;
  }
  std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override {
    const auto n = static_cast<std::uint32_t>(static_cast<RawBuffer*>(data)->bytes.size());
    return [n] { return n; };
  }
  void* createData() override { return new RawBuffer(); }
  void deleteData(void* data) override { delete static_cast<RawBuffer*>(data); }
  bool getKey(void*, rtps::InstanceHandle_t*, bool) override { return false; }
};

struct ParticipantDeleter {
  void operator()(dds::DomainParticipant* p) const {
    p->set_listener(nullptr);
    p->delete_contained_entities();
    dds::DomainParticipantFactory::get_instance()->delete_participant(p);
  }
};
using ParticipantPtr = std::unique_ptr<dds::DomainParticipant, ParticipantDeleter>;

class Core;

// One reference to a topic of the Core (Fast DDS allows one Topic object per name), released
// when the owner goes.
class TopicRef {
 public:
  TopicRef(std::shared_ptr<Core> core, std::string name, dds::Topic* topic)
      : core_(std::move(core)), name_(std::move(name)), topic_(topic) {}
  ~TopicRef();
  TopicRef(const TopicRef&) = delete;
  TopicRef& operator=(const TopicRef&) = delete;
  dds::Topic* get() const { return topic_; }
  const std::string& name() const { return name_; }
  Core& core() const { return *core_; }

 private:
  std::shared_ptr<Core> core_;
  std::string name_;
  dds::Topic* topic_;
};

// Owns the DomainParticipant and everything in it; shared by the participant object and its
// readers and writers so that none of them can outlive the entities they use.
class Core : public std::enable_shared_from_this<Core> {
 public:
  explicit Core(const ParticipantOptions& o) {
    auto* factory = dds::DomainParticipantFactory::get_instance();
    // The XML profiles (FASTRTPS_DEFAULT_PROFILES_FILE: a deployment's peers, locators and
    // security) must be loaded before the default QoS is read, or they are silently ignored.
    if (factory->load_profiles() != ReturnCode_t::RETCODE_OK) {
      fail("loading the XML profiles (FASTRTPS_DEFAULT_PROFILES_FILE)", "");
    }
    dds::DomainParticipantQos pq = factory->get_default_participant_qos();
    pq.name(o.name);
    pq.transport().use_builtin_transports = false;
    auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
    udp->sendBufferSize = kSocketBufferBytes;
    udp->receiveBufferSize = kSocketBufferBytes;
    // Unicast discovery (a deployment's generated profile, dvpf_launch --deployment): initial
    // peers without a port are announced to this many participant ids per host (default 4).
    if (const char* range = std::getenv("DVPF_FASTDDS_PEERS_RANGE"); range != nullptr) {
      const long n = std::strtol(range, nullptr, 10);
      if (n < 1 || n > 100) {
        throw TransportError(std::string("fastdds: DVPF_FASTDDS_PEERS_RANGE='") + range +
                             "' is not an integer in [1, 100]");
      }
      udp->maxInitialPeersRange = static_cast<std::uint32_t>(n);
    }
    pq.transport().user_transports.push_back(udp);
    pq.transport().send_socket_buffer_size = kSocketBufferBytes;
    pq.transport().listen_socket_buffer_size = kSocketBufferBytes;
    participant_.reset(factory->create_participant(static_cast<dds::DomainId_t>(o.domain_id), pq,
                                                   &discovery_, dds::StatusMask::none()));
    if (!participant_) fail("create_participant(domain " + std::to_string(o.domain_id) + ")", "");
    // Contained in the participant: deleted with it.
    publisher_ = participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
    subscriber_ = participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
    if (publisher_ == nullptr || subscriber_ == nullptr) {
      fail("create_publisher/create_subscriber", "");
    }
  }
  Core(const Core&) = delete;
  Core& operator=(const Core&) = delete;

  dds::Publisher* publisher() const { return publisher_; }
  const DiscoveryListener& discovery() const { return discovery_; }

  dds::Subscriber* subscriber() const { return subscriber_; }

  // A topic of the opaque type named `type` (registered on first use; a type registered as
  // a compiled DVPF type in this participant cannot be used raw too).
  std::unique_ptr<TopicRef> acquire_raw_topic(const std::string& name, const std::string& type) {
    std::lock_guard lock(mutex_);
    if (registered_.count(type) != 0) {
      throw TransportError("fastdds: type " + type +
                           " is already used typed in this participant; use another participant "
                           "for raw access");
    }
    register_once(raw_registered_, type, name, "raw " + type,
                  [&] { return dds::TypeSupport(new OpaqueType(type)); });
    return acquire_locked(name, type, "raw " + type);
  }

  // A topic of the compiled type T (registered on first use).
  template <class T>
  std::unique_ptr<TopicRef> acquire_topic(const std::string& name) {
    std::lock_guard lock(mutex_);
    const std::string type = msg::MsgTraits<T>::name;
    if (raw_registered_.count(type) != 0) {
      throw TransportError("fastdds: type " + type + " is already used raw in this participant");
    }
    register_once(registered_, type, name, type,
                  [] { return dds::TypeSupport(new typename FdType<T>::pubsub()); });
    return acquire_locked(name, type, type);
  }

  // Called by ~TopicRef only.
  void release_topic(const std::string& name) {
    std::lock_guard lock(mutex_);
    auto it = topics_.find(name);
    if (it == topics_.end() || --it->second.refs > 0) return;
    participant_->delete_topic(it->second.topic);
    topics_.erase(it);
  }

 private:
  struct TopicEntry {
    dds::Topic* topic = nullptr;
    std::string type;
    int refs = 0;
  };
  template <class MakeSupport>
  void register_once(std::set<std::string>& registered, const std::string& type,
                     const std::string& topic, const std::string& what, MakeSupport make_support) {
    if (!registered.insert(type).second) return;
    dds::TypeSupport ts = make_support();
    if (ts.register_type(participant_.get()) != ReturnCode_t::RETCODE_OK) {
      registered.erase(type);
      fail("register_type(" + what + ")", topic);
    }
  }
  // mutex_ held.
  std::unique_ptr<TopicRef> acquire_locked(const std::string& name, const std::string& type,
                                           const std::string& what) {
    auto it = topics_.find(name);
    if (it != topics_.end()) {
      if (it->second.type != type) {
        throw TransportError("fastdds: topic '" + name + "' has type " + it->second.type +
                             ", not " + type);
      }
      ++it->second.refs;
      return std::make_unique<TopicRef>(shared_from_this(), name, it->second.topic);
    }
    dds::Topic* t = participant_->create_topic(name, type, dds::TOPIC_QOS_DEFAULT);
    if (t == nullptr) fail("create_topic(" + what + ")", name);
    topics_[name] = {t, type, 1};
    return std::make_unique<TopicRef>(shared_from_this(), name, t);
  }

  DiscoveryListener discovery_;  // outlives participant_ (declared first, destroyed last)
  ParticipantPtr participant_;
  dds::Publisher* publisher_ = nullptr;
  dds::Subscriber* subscriber_ = nullptr;
  std::mutex mutex_;
  std::set<std::string> registered_;
  std::set<std::string> raw_registered_;
  std::map<std::string, TopicEntry> topics_;
};

TopicRef::~TopicRef() { core_->release_topic(name_); }

// A data writer of a topic, deleted (before its topic reference is released) when the owner
// goes.
struct WriterDeleter {
  dds::Publisher* publisher = nullptr;
  void operator()(dds::DataWriter* w) const { publisher->delete_datawriter(w); }
};
using WriterPtr = std::unique_ptr<dds::DataWriter, WriterDeleter>;

struct ReaderDeleter {
  dds::Subscriber* subscriber = nullptr;
  void operator()(dds::DataReader* r) const {
    r->set_listener(nullptr);
    subscriber->delete_datareader(r);
  }
};
using ReaderPtr = std::unique_ptr<dds::DataReader, ReaderDeleter>;

WriterPtr create_writer(const TopicRef& topic, const Qos& qos, const std::string& what) {
  dds::Publisher* pub = topic.core().publisher();
  dds::DataWriterQos q = pub->get_default_datawriter_qos();
  apply(qos, q);
  WriterPtr w(pub->create_datawriter(topic.get(), q, nullptr), WriterDeleter{pub});
  if (!w) fail("create_datawriter(" + what + ")", topic.name());
  return w;
}

ReaderPtr create_reader(const TopicRef& topic, const Qos& qos, dds::DataReaderListener* listener,
                        const std::string& what) {
  dds::Subscriber* sub = topic.core().subscriber();
  dds::DataReaderQos q = sub->get_default_datareader_qos();
  apply(qos, q);
  ReaderPtr r(sub->create_datareader(topic.get(), q, listener), ReaderDeleter{sub});
  if (!r) fail("create_datareader(" + what + ")", topic.name());
  return r;
}

int matched_readers(const dds::DataWriter& w) {
  dds::PublicationMatchedStatus st;
  if (w.get_publication_matched_status(st) != ReturnCode_t::RETCODE_OK) return 0;
  return st.current_count;
}

int matched_writers(const dds::DataReader& r) {
  dds::SubscriptionMatchedStatus st;
  if (r.get_subscription_matched_status(st) != ReturnCode_t::RETCODE_OK) return 0;
  return st.current_count;
}

template <class T>
class Writer final : public detail::ErasedWriter {
 public:
  Writer(Core& core, const std::string& topic, const Qos& qos)
      : topic_(core.acquire_topic<T>(topic)),
        writer_(create_writer(*topic_, qos, msg::MsgTraits<T>::name)) {}

  bool write(const void* m) override {
    typename FdType<T>::type sample;
    to_fd(*static_cast<const T*>(m), sample);
    return writer_->write(&sample);
  }
  int matched() const override { return matched_readers(*writer_); }

 private:
  std::unique_ptr<TopicRef> topic_;  // keeps the Core alive
  WriterPtr writer_;                 // declared last: deleted first
};

class Listener final : public dds::DataReaderListener {
 public:
  explicit Listener(detail::ReaderHooks hooks) : hooks_(std::move(hooks)) {}
  void on_data_available(dds::DataReader*) override {
    if (hooks_.on_data) hooks_.on_data();
  }
  void on_requested_deadline_missed(dds::DataReader*,
                                    const dds::RequestedDeadlineMissedStatus&) override {
    if (hooks_.on_deadline_missed) hooks_.on_deadline_missed();
  }

 private:
  detail::ReaderHooks hooks_;
};

template <class T>
class Reader final : public detail::ErasedReader {
 public:
  Reader(Core& core, const std::string& topic, const Qos& qos, detail::ReaderHooks hooks)
      : topic_(core.acquire_topic<T>(topic)),
        listener_(std::make_unique<Listener>(std::move(hooks))),
        reader_(create_reader(*topic_, qos, listener_.get(), msg::MsgTraits<T>::name)) {}

  bool take(void* out) override {
    std::lock_guard lock(mutex_);
    dds::SampleInfo info;
    while (reader_->take_next_sample(&sample_, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) {
        from_fd(sample_, *static_cast<T*>(out));
        return true;
      }
    }
    return false;
  }
  int matched() const override { return matched_writers(*reader_); }

 private:
  std::unique_ptr<TopicRef> topic_;     // keeps the Core alive
  std::unique_ptr<Listener> listener_;  // outlives reader_
  ReaderPtr reader_;
  std::mutex mutex_;                 // guards sample_
  typename FdType<T>::type sample_;  // reused buffer for take_next_sample
};

class RawWriterImpl final : public RawWriter {
 public:
  RawWriterImpl(Core& core, const std::string& topic, const std::string& type, const Qos& qos)
      : topic_(core.acquire_raw_topic(topic, type)),
        writer_(create_writer(*topic_, qos, "raw " + type)) {}
  bool write(std::span<const std::uint8_t> bytes) override {
    if (bytes.size() < 4) return false;
    std::lock_guard lock(mutex_);
    buffer_.bytes.assign(bytes.begin(), bytes.end());
    return writer_->write(&buffer_);
  }
  int matched() const override { return matched_readers(*writer_); }
  bool wait_for_acknowledgments(Duration timeout) override {
    const auto s = std::chrono::duration_cast<std::chrono::seconds>(timeout);
    const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(timeout - s);
    const eprosima::fastrtps::Duration_t d(static_cast<std::int32_t>(s.count()),
                                           static_cast<std::uint32_t>(ns.count()));
    return writer_->wait_for_acknowledgments(d) == ReturnCode_t::RETCODE_OK;
  }

 private:
  std::unique_ptr<TopicRef> topic_;
  WriterPtr writer_;
  std::mutex mutex_;
  RawBuffer buffer_;
};

class RawReaderImpl final : public RawReader {
 public:
  RawReaderImpl(Core& core, const std::string& topic, const std::string& type, const Qos& qos,
                std::function<void()> on_data)
      : topic_(core.acquire_raw_topic(topic, type)),
        listener_(std::make_unique<Listener>(detail::ReaderHooks{std::move(on_data), {}})),
        reader_(create_reader(*topic_, qos, listener_.get(), "raw " + type)) {}
  std::optional<RawSample> take() override {
    std::lock_guard lock(mutex_);
    dds::SampleInfo info;
    RawBuffer b;
    while (reader_->take_next_sample(&b, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      RawSample s;
      s.bytes = std::move(b.bytes);
      s.source_timestamp_ns = info.source_timestamp.to_ns();
      s.received_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                          std::chrono::system_clock::now().time_since_epoch())
                          .count();
      return s;
    }
    return std::nullopt;
  }
  int matched() const override { return matched_writers(*reader_); }

 private:
  std::unique_ptr<TopicRef> topic_;
  std::unique_ptr<Listener> listener_;
  ReaderPtr reader_;
  std::mutex mutex_;
};

class FastDdsParticipant final : public Participant {
 public:
  explicit FastDdsParticipant(const ParticipantOptions& o)
      : domain_id_(o.domain_id), core_(std::make_shared<Core>(o)) {}
  std::string vendor() const override { return "fastdds"; }
  int domain_id() const override { return domain_id_; }

  std::unique_ptr<detail::ErasedWriter> create_writer(msg::MsgKind kind, const std::string& topic,
                                                      const Qos& qos) override {
    return msg::visit_kind(kind, [&](auto t) -> std::unique_ptr<detail::ErasedWriter> {
      return std::make_unique<Writer<typename decltype(t)::type>>(*core_, topic, qos);
    });
  }
  std::unique_ptr<detail::ErasedReader> create_reader(msg::MsgKind kind, const std::string& topic,
                                                      const Qos& qos,
                                                      detail::ReaderHooks hooks) override {
    return msg::visit_kind(kind, [&](auto t) -> std::unique_ptr<detail::ErasedReader> {
      return std::make_unique<Reader<typename decltype(t)::type>>(*core_, topic, qos,
                                                                  std::move(hooks));
    });
  }
  std::unique_ptr<RawWriter> create_raw_writer(const std::string& topic, const std::string& type,
                                               const Qos& qos) override {
    return std::make_unique<RawWriterImpl>(*core_, topic, type, qos);
  }
  std::unique_ptr<RawReader> create_raw_reader(const std::string& topic, const std::string& type,
                                               const Qos& qos,
                                               std::function<void()> on_data) override {
    return std::make_unique<RawReaderImpl>(*core_, topic, type, qos, std::move(on_data));
  }
  std::vector<EndpointInfo> discovered_endpoints() const override {
    return core_->discovery().endpoints();
  }

 private:
  int domain_id_;
  std::shared_ptr<Core> core_;
};

}  // namespace

std::unique_ptr<Participant> make_participant(const ParticipantOptions& options) {
  return std::make_unique<FastDdsParticipant>(options);
}

}  // namespace dvpf::transport::fastdds
