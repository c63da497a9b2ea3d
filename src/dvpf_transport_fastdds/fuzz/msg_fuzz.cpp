// libFuzzer target: the receive path of every IDL type through Fast DDS. The first input byte
// picks the type (modulo the 13 topic types); the rest is the serialized payload as it arrives
// on the wire (4-byte encapsulation header, then CDR). Path: the generated TopicDataType's
// deserialize (what a DataReader runs on every received sample, with Fast CDR), our converter
// to the neutral message (from_fd), then msg::validate (what every DVPF subscriber runs).
// Nothing may crash, leak or read out of bounds, whatever lengths the sequences claim
// (multi-megabyte types included).
//
// DVPF_FUZZ_WRITE_SEEDS=DIR: writes one valid sample per type (small sequences) to DIR as
// seed corpus and exits.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include <fastdds/rtps/common/SerializedPayload.h>

#include "convert.hpp"
#include "dvpf/msg/fields.hpp"
#include "dvpf/testing/messages.hpp"
#include "dvpf/msg/validation.hpp"

namespace {

using namespace dvpf;
using transport::fastdds::FdType;

template <class T>
void receive(const std::uint8_t* data, std::size_t size) {
  static typename FdType<T>::pubsub pubsub;
  if (size > 64u << 20) return;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(size));
  if (size > 0) std::memcpy(payload.data, data, size);
  payload.length = static_cast<std::uint32_t>(size);
  typename FdType<T>::type sample;
  if (!pubsub.deserialize(&payload, &sample)) return;  // the reader drops it
  T m;
  transport::fastdds::from_fd(sample, m);
  const msg::Validation v = msg::validate(m);
  (void)v;
}

template <class T>
void write_seed(const std::filesystem::path& dir, int index) {
  typename FdType<T>::pubsub pubsub;
  for (std::size_t len : {std::size_t{0}, std::size_t{3}}) {
    const T m = msg::testing::random_message<T>(7 + len, len);
    typename FdType<T>::type sample;
    transport::fastdds::to_fd(m, sample);
    eprosima::fastrtps::rtps::SerializedPayload_t payload(1u << 20);
    if (!pubsub.serialize(&sample, &payload)) std::abort();
    std::string bytes(1, static_cast<char>(index));
    bytes.append(reinterpret_cast<const char*>(payload.data), payload.length);
    std::ofstream(dir / (std::string(msg::MsgTraits<T>::name + 11) + "_" + std::to_string(len)),
                  std::ios::binary)
        << bytes;
  }
}

using Receive = void (*)(const std::uint8_t*, std::size_t);
#define DVPF_RECEIVE(T) &receive<msg::T>,
const Receive kReceive[] = {DVPF_MSG_TOPIC_TYPES(DVPF_RECEIVE)};
#undef DVPF_RECEIVE
constexpr std::size_t kTypes = sizeof(kReceive) / sizeof(kReceive[0]);

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  if (const char* dir = std::getenv("DVPF_FUZZ_WRITE_SEEDS")) {
    std::filesystem::create_directories(dir);
    int i = 0;
#define DVPF_SEED(T) write_seed<msg::T>(dir, i++);
    DVPF_MSG_TOPIC_TYPES(DVPF_SEED)
#undef DVPF_SEED
    std::exit(0);
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  kReceive[data[0] % kTypes](data + 1, size - 1);
  return 0;
}
