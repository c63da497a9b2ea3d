#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>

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

// Owns the DomainParticipant and everything in it; shared by the participant object and its
// readers and writers so that none of them can outlive the entities they use.
class Core {
 public:
  explicit Core(const ParticipantOptions& o) {
    auto* factory = dds::DomainParticipantFactory::get_instance();
    dds::DomainParticipantQos pq = factory->get_default_participant_qos();
    pq.name(o.name);
    pq.transport().use_builtin_transports = false;
    auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
    udp->sendBufferSize = kSocketBufferBytes;
    udp->receiveBufferSize = kSocketBufferBytes;
    pq.transport().user_transports.push_back(udp);
    pq.transport().send_socket_buffer_size = kSocketBufferBytes;
    pq.transport().listen_socket_buffer_size = kSocketBufferBytes;
    participant_ = factory->create_participant(static_cast<dds::DomainId_t>(o.domain_id), pq);
    if (participant_ == nullptr)
      fail("create_participant(domain " + std::to_string(o.domain_id) + ")", "");
    publisher_ = participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
    subscriber_ = participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
    if (publisher_ == nullptr || subscriber_ == nullptr) {
      participant_->delete_contained_entities();
      factory->delete_participant(participant_);
      fail("create_publisher/create_subscriber", "");
    }
  }
  ~Core() {
    participant_->delete_contained_entities();
    dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
  Core(const Core&) = delete;
  Core& operator=(const Core&) = delete;

  dds::Publisher* publisher() const { return publisher_; }
  dds::Subscriber* subscriber() const { return subscriber_; }

  // Returns the topic (reference-counted; Fast DDS allows one Topic object per name).
  template <class T>
  dds::Topic* acquire_topic(const std::string& name) {
    std::lock_guard lock(mutex_);
    const std::string type = msg::MsgTraits<T>::name;
    if (registered_.insert(type).second) {
      dds::TypeSupport ts(new typename FdType<T>::pubsub());
      if (ts.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
        registered_.erase(type);
        fail("register_type(" + type + ")", name);
      }
    }
    auto it = topics_.find(name);
    if (it != topics_.end()) {
      if (it->second.type != type) {
        throw TransportError("fastdds: topic '" + name + "' has type " + it->second.type +
                             ", not " + type);
      }
      ++it->second.refs;
      return it->second.topic;
    }
    dds::Topic* t = participant_->create_topic(name, type, dds::TOPIC_QOS_DEFAULT);
    if (t == nullptr) fail("create_topic(" + type + ")", name);
    topics_[name] = {t, type, 1};
    return t;
  }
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
  dds::DomainParticipant* participant_ = nullptr;
  dds::Publisher* publisher_ = nullptr;
  dds::Subscriber* subscriber_ = nullptr;
  std::mutex mutex_;
  std::set<std::string> registered_;
  std::map<std::string, TopicEntry> topics_;
};

template <class T>
class Writer final : public detail::ErasedWriter {
 public:
  Writer(std::shared_ptr<Core> core, const std::string& topic, const Qos& qos)
      : core_(std::move(core)), topic_name_(topic), topic_(core_->acquire_topic<T>(topic)) {
    dds::DataWriterQos q = core_->publisher()->get_default_datawriter_qos();
    apply(qos, q);
    writer_ = core_->publisher()->create_datawriter(topic_, q, nullptr);
    if (writer_ == nullptr) {
      core_->release_topic(topic_name_);
      fail(std::string("create_datawriter(") + msg::MsgTraits<T>::name + ")", topic);
    }
  }
  ~Writer() override {
    core_->publisher()->delete_datawriter(writer_);
    core_->release_topic(topic_name_);
  }
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  bool write(const void* m) override {
    typename FdType<T>::type sample;
    to_fd(*static_cast<const T*>(m), sample);
    return writer_->write(&sample);
  }
  int matched() const override {
    dds::PublicationMatchedStatus st;
    if (writer_->get_publication_matched_status(st) != ReturnCode_t::RETCODE_OK) return 0;
    return st.current_count;
  }

 private:
  std::shared_ptr<Core> core_;
  std::string topic_name_;
  dds::Topic* topic_;
  dds::DataWriter* writer_ = nullptr;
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
  Reader(std::shared_ptr<Core> core, const std::string& topic, const Qos& qos,
         detail::ReaderHooks hooks)
      : core_(std::move(core)),
        topic_name_(topic),
        topic_(core_->acquire_topic<T>(topic)),
        listener_(std::make_unique<Listener>(std::move(hooks))) {
    dds::DataReaderQos q = core_->subscriber()->get_default_datareader_qos();
    apply(qos, q);
    reader_ = core_->subscriber()->create_datareader(topic_, q, listener_.get());
    if (reader_ == nullptr) {
      core_->release_topic(topic_name_);
      fail(std::string("create_datareader(") + msg::MsgTraits<T>::name + ")", topic);
    }
  }
  ~Reader() override {
    reader_->set_listener(nullptr);
    core_->subscriber()->delete_datareader(reader_);
    core_->release_topic(topic_name_);
  }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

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
  int matched() const override {
    dds::SubscriptionMatchedStatus st;
    if (reader_->get_subscription_matched_status(st) != ReturnCode_t::RETCODE_OK) return 0;
    return st.current_count;
  }

 private:
  std::shared_ptr<Core> core_;
  std::string topic_name_;
  dds::Topic* topic_;
  std::unique_ptr<Listener> listener_;
  dds::DataReader* reader_ = nullptr;
  std::mutex mutex_;                 // guards sample_
  typename FdType<T>::type sample_;  // reused buffer for take_next_sample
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
      return std::make_unique<Writer<typename decltype(t)::type>>(core_, topic, qos);
    });
  }
  std::unique_ptr<detail::ErasedReader> create_reader(msg::MsgKind kind, const std::string& topic,
                                                      const Qos& qos,
                                                      detail::ReaderHooks hooks) override {
    return msg::visit_kind(kind, [&](auto t) -> std::unique_ptr<detail::ErasedReader> {
      return std::make_unique<Reader<typename decltype(t)::type>>(core_, topic, qos,
                                                                  std::move(hooks));
    });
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
