#include "dvpf/transport/factory.hpp"

#include "dvpf/transport/cyclone.hpp"
#include "dvpf/transport/fastdds.hpp"
#include "dvpf/transport/inprocess.hpp"

namespace dvpf::transport {

std::unique_ptr<Participant> make_participant(const ParticipantOptions& options) {
  switch (options.vendor) {
    case Vendor::kCycloneDds:
      return cyclone::make_participant(options);
    case Vendor::kFastDds:
      return fastdds::make_participant(options);
    case Vendor::kInProcess:
      return make_inprocess_participant(options.domain_id);
  }
  throw TransportError("make_participant: unknown vendor");
}

std::unique_ptr<Participant> make_participant(int argc, const char* const* argv,
                                              ParticipantOptions defaults) {
  return make_participant(participant_options_from(argc, argv, std::move(defaults)));
}

}  // namespace dvpf::transport
