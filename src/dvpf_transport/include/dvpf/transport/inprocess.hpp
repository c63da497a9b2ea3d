// The in-process transport: the same Participant interface over a bus in this process, for
// unit tests of nodes (deterministic: delivery is synchronous, on the publishing thread).
// Participants of one domain id share a bus. QoS: keep-last depth of the subscriber and
// transient-local history of the publisher are honoured; reliability and deadlines are not
// simulated (nothing is ever lost).
#pragma once

#include <memory>

#include "dvpf/transport/participant.hpp"

namespace dvpf::transport {

/// A participant on the process-wide in-process bus of `domain_id`.
std::unique_ptr<Participant> make_inprocess_participant(int domain_id = 0);

}  // namespace dvpf::transport
