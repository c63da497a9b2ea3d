// Every topic message type as a GoogleTest type list, from the one X-macro list of
// dvpf/msg/fields.hpp: a typed test over MessageTopicTypes covers a new message type without an
// edit. Names dvpf_transport types: the consumer links dvpf_transport.
#pragma once

#include <gtest/gtest.h>

#include "dvpf/msg/fields.hpp"
#include "dvpf/msg/messages.hpp"

namespace dvpf::msg::testing {
namespace detail {
// Drops the leading placeholder that lets the X-macro put a comma before every type.
template <class Placeholder, class... T>
struct TypesAfterFirst {
  using type = ::testing::Types<T...>;
};
}  // namespace detail

#define DVPF_TESTING_COMMA_TYPE(T) , ::dvpf::msg::T
/// Every message type that travels on a topic, in the order of DVPF_MSG_TOPIC_TYPES.
using MessageTopicTypes =
    detail::TypesAfterFirst<void DVPF_MSG_TOPIC_TYPES(DVPF_TESTING_COMMA_TYPE)>::type;
#undef DVPF_TESTING_COMMA_TYPE

}  // namespace dvpf::msg::testing
