// dvpf_belief_tracker: the BP filter over DDS (see belief_tracker_node.hpp).
#include <iostream>

#include "dvpf/estimator/belief_tracker_node.hpp"
#include "dvpf/io/log.hpp"
#include "dvpf/io/stop_signal.hpp"
#include "dvpf/node/node_support.hpp"
#include "dvpf/transport/factory.hpp"

namespace est = dvpf::estimator;
namespace node = dvpf::node;

int main(int argc, char** argv) {
  return node::node_main(
      "dvpf_belief_tracker",
      "Tracks the belief over the 4D lattice from the vehicle pose (dvpf/vehicle/pose) and the "
      "commanded velocity (dvpf/vehicle/cmd_vel) with the latched transition model "
      "(dvpf/model/transition; until one arrives: model_file, else a nominal model), and "
      "publishes the sparse belief (dvpf/belief/sparse) and its mean (dvpf/belief/estimate) at "
      "the filter rate.",
      argc, argv, [](const node::NodeCommandLine& cl) {
        est::BeliefTrackerParams p = est::load_belief_tracker_params(cl.params_file);
        const auto popts = cl.participant_options(p.common);
        if (cl.print_params) {
          std::cout << est::to_yaml(p);
          return 0;
        }
        auto model = est::initial_model(p);
        auto participant = dvpf::transport::make_participant(popts);
        {
          const auto clock = node::make_node_clock(p.common, *participant);
          est::BeliefTrackerNode node(p, std::move(model), *participant);
          node::HeartbeatPublisher hb(
              *participant, p.common.node_name, p.common.heartbeat_hz,
              [&] {
                const auto s = node.stats();
                return std::pair{s.has_model ? dvpf::msg::Health::kOk : dvpf::msg::Health::kWarn,
                                 (s.has_model ? "model " + std::to_string(s.model_version)
                                              : std::string("waiting for a model")) +
                                     ", beliefs " + std::to_string(s.beliefs_published) +
                                     ", rejected poses " + std::to_string(s.poses_rejected) +
                                     ", commands " + std::to_string(s.commands_rejected) +
                                     ", models " + std::to_string(s.models_rejected)};
              },
              *clock);
          dvpf::io::log_info("belief tracker running (", participant->vendor(), ", domain ",
                             participant->domain_id(), ", ",
                             p.model_file.empty() ? "nominal model" : p.model_file.string(),
                             "); Ctrl-C to stop");
          node::wait_for_stop(std::chrono::milliseconds(10000), [&] {
            const auto s = node.stats();
            dvpf::io::log_debug("poses ", s.poses_received, ", beliefs ", s.beliefs_published);
          });
          const auto s = node.stats();
          dvpf::io::log_info("stopped by signal ", dvpf::io::stop_signal(), ": poses ",
                             s.poses_received, " (rejected ", s.poses_rejected, "), commands ",
                             s.commands_received, " (rejected ", s.commands_rejected, "), models ",
                             s.models_received, " (rejected ", s.models_rejected,
                             "), filter steps ", s.filter_steps, ", reinitialisations ",
                             s.reinitialisations, ", timeline resets ", s.timeline_resets,
                             ", beliefs ", s.beliefs_published, ", publish failures ",
                             s.publish_failures, ", heartbeats ", hb.published());
        }
        return 0;
      });
}
