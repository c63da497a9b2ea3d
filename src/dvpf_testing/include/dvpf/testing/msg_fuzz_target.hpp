// The shared part of the per-vendor message fuzz targets (dvpf_fuzz_cyclone_msg,
// dvpf_fuzz_fastdds_msg): the first input byte picks the topic type (modulo the number of topic
// types, from the X-macro list), the rest goes to the vendor's receive path; with
// DVPF_FUZZ_WRITE_SEEDS=DIR one valid sample per type (sequence lengths 0 and 3) is written to DIR
// as seed corpus. The vendor supplies Wire<T>::receive(data, size) and Wire<T>::serialize(m)
// (the bytes as they arrive on the wire). Names dvpf_transport types: the consumer links it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "dvpf/msg/fields.hpp"
#include "dvpf/msg/messages.hpp"
#include "dvpf/testing/messages.hpp"

namespace dvpf::testing {

template <template <class> class Wire>
struct MsgFuzzTarget {
  using Receive = void (*)(const std::uint8_t*, std::size_t);

  /// LLVMFuzzerInitialize: writes the seeds and exits when DVPF_FUZZ_WRITE_SEEDS is set.
  static int initialize() {
    const char* dir = std::getenv("DVPF_FUZZ_WRITE_SEEDS");
    if (dir == nullptr) return 0;
    std::filesystem::create_directories(dir);
    int index = 0;
#define DVPF_TESTING_SEED(T) write_seeds<msg::T>(dir, index++);
    DVPF_MSG_TOPIC_TYPES(DVPF_TESTING_SEED)
#undef DVPF_TESTING_SEED
    std::exit(0);
  }

  /// LLVMFuzzerTestOneInput.
  static int test_one_input(const std::uint8_t* data, std::size_t size) {
#define DVPF_TESTING_RECEIVE(T) &Wire<msg::T>::receive,
    static const Receive kReceive[] = {DVPF_MSG_TOPIC_TYPES(DVPF_TESTING_RECEIVE)};
#undef DVPF_TESTING_RECEIVE
    constexpr std::size_t kTypes = sizeof(kReceive) / sizeof(kReceive[0]);
    if (size < 1) return 0;
    kReceive[data[0] % kTypes](data + 1, size - 1);
    return 0;
  }

 private:
  template <class T>
  static void write_seeds(const std::filesystem::path& dir, int index) {
    for (std::size_t len : {std::size_t{0}, std::size_t{3}}) {
      const T m = msg::testing::random_message<T>(7 + len, len);
      std::string bytes(1, static_cast<char>(index));
      bytes += Wire<T>::serialize(m);
      // The type name without "dvpf_msgs::" (11 characters), then the sequence length.
      std::ofstream(dir / (std::string(msg::MsgTraits<T>::name + 11) + "_" + std::to_string(len)),
                    std::ios::binary)
          << bytes;
    }
  }
};

}  // namespace dvpf::testing
