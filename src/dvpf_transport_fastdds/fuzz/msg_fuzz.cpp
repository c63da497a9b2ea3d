// libFuzzer target: the receive path of every IDL type through Fast DDS. The first input byte
// picks the type (modulo the number of topic types); the rest is the serialized payload as it
// arrives on the wire (4-byte encapsulation header, then CDR). Path: the generated TopicDataType's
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
#include "dvpf/msg/validation.hpp"
#include "dvpf/testing/msg_fuzz_target.hpp"

namespace {

using namespace dvpf;
using transport::fastdds::FdType;

// The wire path of type T: receive (the generated type's deserialize, from_fd, validate) and
// serialize (a seed as a Fast DDS writer puts it on the wire).
template <class T>
struct FastDdsWire {
  static void receive(const std::uint8_t* data, std::size_t size) {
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

  static std::string serialize(const T& m) {
    typename FdType<T>::pubsub pubsub;
    typename FdType<T>::type sample;
    transport::fastdds::to_fd(m, sample);
    eprosima::fastrtps::rtps::SerializedPayload_t payload(1u << 20);
    if (!pubsub.serialize(&sample, &payload)) std::abort();
    return std::string(reinterpret_cast<const char*>(payload.data), payload.length);
  }
};

using Target = dvpf::testing::MsgFuzzTarget<FastDdsWire>;

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) { return Target::initialize(); }

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return Target::test_one_input(data, size);
}
