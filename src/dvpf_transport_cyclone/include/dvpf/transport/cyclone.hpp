// The Cyclone DDS backend of dvpf_transport. Node code normally goes through
// dvpf::transport::make_participant() (package dvpf_transport_dds) instead.
#pragma once

#include <memory>
#include <string>

#include "dvpf/transport/options.hpp"
#include "dvpf/transport/participant.hpp"

namespace dvpf::transport::cyclone {

/// The large-message configuration applied to every domain this backend creates:
/// MaxMessageSize 65500 B, FragmentSize 62000 B, socket buffers up to 4 MB, WhcHigh 16 MB.
/// When CYCLONEDDS_URI is set, it is appended, so its settings win.
std::string default_config();

/// A participant on `options.domain_id`. Throws TransportError when Cyclone refuses.
std::unique_ptr<Participant> make_participant(const ParticipantOptions& options);

}  // namespace dvpf::transport::cyclone
