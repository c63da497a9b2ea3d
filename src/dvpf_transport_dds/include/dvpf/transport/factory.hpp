// Creates a Participant for the vendor chosen at run time. This is the one header node code
// needs besides participant.hpp / service.hpp: link dvpf_transport_dds::dvpf_transport_dds.
//
//   auto participant = dvpf::transport::make_participant(argc, argv);  // --dds, DVPF_DDS
//   auto pub = participant->create_publisher<dvpf::msg::PoseStamped>("dvpf/pose",
//                                                                  Qos::sensor());
#pragma once

#include <memory>

#include "dvpf/transport/options.hpp"
#include "dvpf/transport/participant.hpp"

namespace dvpf::transport {

/// A participant of options.vendor on options.domain_id. Throws TransportError when the
/// middleware refuses.
std::unique_ptr<Participant> make_participant(const ParticipantOptions& options);

/// make_participant(participant_options_from(argc, argv)): `--dds cyclonedds|fastdds|
/// inprocess`, `--domain-id N`, or DVPF_DDS / DVPF_DOMAIN_ID; Cyclone DDS on domain 0 by
/// default. Throws std::invalid_argument for bad option values.
std::unique_ptr<Participant> make_participant(int argc, const char* const* argv,
                                              ParticipantOptions defaults = {});

}  // namespace dvpf::transport
