// Conversions between dvpf::msg structs and the fastddsgen-generated classes (private).
// The generated classes live in namespace dvpf_msgs; every member has a `T& name()`
// accessor. from_fd() moves sequences and strings out of the generated sample.
#pragma once

#include <array>
#include <exception>
#include <string>
#include <type_traits>
#include <vector>

#include <fastcdr/exceptions/Exception.h>

#include <dvpf_idl/fastdds/Common.h>
#include <dvpf_idl/fastdds/CommonPubSubTypes.h>
#include <dvpf_idl/fastdds/Learner.h>
#include <dvpf_idl/fastdds/LearnerPubSubTypes.h>
#include <dvpf_idl/fastdds/Perception.h>
#include <dvpf_idl/fastdds/PerceptionPubSubTypes.h>
#include <dvpf_idl/fastdds/Planning.h>
#include <dvpf_idl/fastdds/PlanningPubSubTypes.h>
#include <dvpf_idl/fastdds/Vehicle.h>
#include <dvpf_idl/fastdds/VehiclePubSubTypes.h>

#include "dvpf/msg/fields.hpp"
#include "dvpf/msg/messages.hpp"

namespace dvpf::transport::fastdds {

/// The generated TopicDataType with a deserialize() that never throws. fastddsgen's code
/// catches only Fast CDR's NotEnoughMemoryException; a received sample with, for example, a
/// boolean byte other than 0 or 1 makes Fast CDR throw BadParamException out of the
/// DataReader's take() and terminates the node (found by ./dvpf fuzz fastdds_msg; regression
/// input src/dvpf_transport_fastdds/fuzz/regressions/msg/). A sample that does not decode is
/// dropped like a truncated one.
template <class PubSub>
class SafePubSubType : public PubSub {
 public:
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    try {
      return PubSub::deserialize(payload, data);
    } catch (const eprosima::fastcdr::exception::Exception&) {
      return false;
    } catch (const std::exception&) {  // std::bad_alloc, std::length_error
      return false;
    }
  }
};

/// The generated class and its TopicDataType of a neutral message type.
template <class T>
struct FdType;
#define DVPF_FD_TYPE(T)                                        \
  template <>                                                  \
  struct FdType<msg::T> {                                      \
    using type = ::dvpf_msgs::T;                               \
    using pubsub = SafePubSubType<::dvpf_msgs::T##PubSubType>; \
  };
DVPF_MSG_ALL_TYPES(DVPF_FD_TYPE)
#undef DVPF_FD_TYPE

#define DVPF_FD_DECL(T)                           \
  void to_fd(const msg::T& s, ::dvpf_msgs::T& d); \
  void from_fd(::dvpf_msgs::T& s, msg::T& d);
DVPF_MSG_ALL_TYPES(DVPF_FD_DECL)
#undef DVPF_FD_DECL

template <class A, class B>
requires std::is_arithmetic_v<A> && std::is_arithmetic_v<B>
inline void to_fd(const A& s, B& d) {
  static_assert(sizeof(A) == sizeof(B), "neutral and generated field sizes differ");
  d = static_cast<B>(s);
}
template <class A, class B>
requires std::is_arithmetic_v<A> && std::is_arithmetic_v<B>
inline void from_fd(B& s, A& d) {
  static_assert(sizeof(A) == sizeof(B), "neutral and generated field sizes differ");
  d = static_cast<A>(s);
}
inline void to_fd(const std::string& s, std::string& d) { d = s; }
inline void from_fd(std::string& s, std::string& d) { d = std::move(s); }

template <class E, class F>
inline void to_fd(const std::vector<E>& s, std::vector<F>& d) {
  if constexpr (std::is_same_v<E, F>) {
    d = s;
  } else {
    d.resize(s.size());
    for (std::size_t i = 0; i < s.size(); ++i) to_fd(s[i], d[i]);
  }
}
template <class E, class F>
inline void from_fd(std::vector<F>& s, std::vector<E>& d) {
  if constexpr (std::is_same_v<E, F>) {
    d = std::move(s);
  } else {
    d.resize(s.size());
    for (std::size_t i = 0; i < s.size(); ++i) from_fd(s[i], d[i]);
  }
}
template <class E, class F, std::size_t N>
inline void to_fd(const std::array<E, N>& s, std::array<F, N>& d) {
  for (std::size_t i = 0; i < N; ++i) to_fd(s[i], d[i]);
}
template <class E, class F, std::size_t N>
inline void from_fd(std::array<F, N>& s, std::array<E, N>& d) {
  for (std::size_t i = 0; i < N; ++i) from_fd(s[i], d[i]);
}

}  // namespace dvpf::transport::fastdds
