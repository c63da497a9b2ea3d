// libFuzzer target: the receive path of every IDL type through Cyclone DDS. The first input
// byte picks the type (modulo the number of topic types); the rest is the serialized sample as it
// arrives on the wire (4-byte encapsulation header, then XCDR1). Path: Cyclone's own checks
// (dds_stream_normalize, which a reader runs on every received sample before it is stored),
// the generated C type (dds_stream_read_sample), our converter to the neutral message
// (from_c), then msg::validate (what every DVPF subscriber runs). Nothing may crash, leak or
// read out of bounds, whatever lengths the sequences claim (multi-megabyte types included).
//
// DVPF_FUZZ_WRITE_SEEDS=DIR: writes one valid sample per type (small sequences) to DIR as
// seed corpus and exits (dvpf/testing/msg_fuzz_target.hpp).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <dds/ddsi/ddsi_cdrstream.h>
#include <dds/ddsi/ddsi_serdata_default.h>

#include "convert.hpp"
#include "dvpf/msg/fields.hpp"
#include "dvpf/msg/validation.hpp"
#include "dvpf/testing/msg_fuzz_target.hpp"

namespace {

using namespace dvpf;
using transport::cyclone::CType;

// The parts of a ddsi_sertype_default that the stream functions read, from a descriptor (as
// ddsi_sertype_default_init fills them for a final type with XCDR1).
struct SerType {
  ddsi_sertype_default st{};
  explicit SerType(const dds_topic_descriptor_t* d) {
    st.encoding_format = CDR_ENC_FORMAT_PLAIN;
    st.write_encoding_version = CDR_ENC_VERSION_1;
    st.type.size = d->m_size;
    st.type.align = d->m_align;
    st.type.flagset = d->m_flagset;
    st.type.keys.nkeys = 0;
    st.type.keys.keys = nullptr;
    st.type.ops.nops = dds_stream_countops(d->m_ops, d->m_nkeys, d->m_keys);
    st.type.ops.ops = const_cast<uint32_t*>(d->m_ops);
    st.opt_size_xcdr1 = 0;  // no memcpy fast path: the general reader on every sample
    st.opt_size_xcdr2 = 0;
  }
};

// The wire path of type T: receive (Cyclone's checks, the generated type, from_c, validate)
// and serialize (a seed as a Cyclone writer puts it on the wire).
template <class T>
struct CycloneWire {
  static void receive(const std::uint8_t* data, std::size_t size) {
    static const SerType type(CType<T>::descriptor());
    if (size < 4 || size > 64u << 20) return;
    // Encapsulation header: 00 00 = CDR big endian, 00 01 = CDR little endian (XCDR1).
    if (data[0] != 0 || (data[1] != 0 && data[1] != 1)) return;
    const bool bswap = (data[1] == 1) != (DDSRT_ENDIAN == DDSRT_LITTLE_ENDIAN);
    // normalize works in place; never a null buffer (Cyclone's receive buffers never are)
    std::vector<unsigned char> body;
    body.reserve(size - 4 + 1);
    body.assign(data + 4, data + size);
    std::uint32_t actual = 0;
    if (!dds_stream_normalize(body.data(), static_cast<std::uint32_t>(body.size()), bswap,
                              CDR_ENC_VERSION_1, &type.st, false, &actual)) {
      return;  // Cyclone drops the sample: it never reaches a reader
    }
    dds_istream_t is;
    dds_istream_init(&is, actual, body.data(), CDR_ENC_VERSION_1);
    typename CType<T>::type sample{};
    dds_stream_read_sample(&is, &sample, &type.st);
    T m;
    transport::cyclone::from_c(sample, m);
    const msg::Validation v = msg::validate(m);
    (void)v;
    dds_stream_free_sample(&sample, type.st.type.ops.ops);
    dds_istream_fini(&is);
  }

  static std::string serialize(const T& m) {
    const SerType type(CType<T>::descriptor());
    transport::cyclone::Arena arena;
    typename CType<T>::type c{};
    transport::cyclone::to_c(m, c, arena);
    dds_ostream_t os;
    dds_ostream_init(&os, 0, CDR_ENC_VERSION_1);
    if (!dds_stream_write_sample(&os, &c, &type.st)) std::abort();
    const unsigned char header[4] = {0, DDSRT_ENDIAN == DDSRT_LITTLE_ENDIAN ? 1 : 0, 0, 0};
    std::string bytes(reinterpret_cast<const char*>(header), 4);
    bytes.append(reinterpret_cast<const char*>(os.m_buffer), os.m_index);
    dds_ostream_fini(&os);
    return bytes;
  }
};

using Target = dvpf::testing::MsgFuzzTarget<CycloneWire>;

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) { return Target::initialize(); }

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return Target::test_one_input(data, size);
}
