// dvpf_learner_service: the learning jobs of dvpf_learn as a DDS service (learner_service.hpp).
#include <iostream>

#include "dvpf/io/log.hpp"
#include "dvpf/io/stop_signal.hpp"
#include "dvpf/learner/learner_service.hpp"
#include "dvpf/node/node_support.hpp"
#include "dvpf/transport/factory.hpp"

namespace node = dvpf::node;
namespace ln = dvpf::learner;

int main(int argc, char** argv) {
  return node::node_main(
      "dvpf_learner_service",
      "Serves learning requests on dvpf/learner/{request,reply,progress}: learn transition "
      "(1), learn reward (2, DVPF and vanilla QMDP-RCNN), plan / evaluate (3, Table 2) over "
      "demonstrations named in the request (CSV files or dvpf_bag folders on this host). Publishes "
      "the transition model "
      "(dvpf/model/transition) and the policy field (dvpf/model/policy_field) latched, and a "
      "heartbeat (dvpf/heartbeat).",
      argc, argv, [&](const node::NodeCommandLine& cl) {
        ln::LearnerServiceParams p = ln::load_learner_service_params(cl.params_file);
        const auto popts = cl.participant_options(p.common);
        if (cl.print_params) {
          std::cout << ln::to_yaml(p);
          return 0;
        }
        auto participant = dvpf::transport::make_participant(popts);
        {
          const auto clock = node::make_node_clock(p.common, *participant);
          ln::LearnerService service(p, *participant, [&clock] { return clock->now_ns(); });
          node::HeartbeatPublisher hb(
              *participant, p.common.node_name, p.common.heartbeat_hz,
              [&] {
                const ln::LearnerServiceStats s = service.stats();
                std::string detail = s.busy ? "busy: " + s.stage : std::string("idle");
                detail += ", requests " + std::to_string(s.requests) + " (failed " +
                          std::to_string(s.failed) + ")";
                return std::pair{dvpf::msg::Health::kOk, detail};
              },
              *clock);
          dvpf::io::log_info("learner service on ", participant->vendor(), " domain ",
                             participant->domain_id(), ", results in ", p.output_dir.string(),
                             "; Ctrl-C to stop");
          while (!dvpf::io::stop_requested()) service.serve_one(std::chrono::milliseconds(100));
          const ln::LearnerServiceStats s = service.stats();
          dvpf::io::log_info("stopped by signal ", dvpf::io::stop_signal(), ": requests ",
                             s.requests, " (succeeded ", s.succeeded, ", failed ", s.failed,
                             ", invalid ", s.invalid_requests, "), models ", s.models_published,
                             ", fields ", s.fields_published, ", heartbeats ", hb.published());
        }
        return 0;
      });
}
