// The Fast DDS backend of dvpf_transport. Node code normally goes through
// dvpf::transport::make_participant() (package dvpf_transport_dds) instead.
#pragma once

#include <memory>

#include "dvpf/transport/options.hpp"
#include "dvpf/transport/participant.hpp"

namespace dvpf::transport::fastdds {

/// Socket buffer size of the UDPv4 transport this backend installs (4 MiB).
inline constexpr unsigned kSocketBufferBytes = 4U << 20;

/// A participant on `options.domain_id` with the large-message settings: one UDPv4
/// transport with 4 MiB socket buffers (built-in transports off, so no shared memory), and
/// PREALLOCATED_WITH_REALLOC_MEMORY_MODE on every reader and writer (fastddsgen's max size
/// counts unbounded sequences as 100 elements). Throws TransportError when Fast DDS refuses.
std::unique_ptr<Participant> make_participant(const ParticipantOptions& options);

}  // namespace dvpf::transport::fastdds
