// dvpf_perception: camera point clouds -> voxel grids on the planning lattice.
#include <iostream>

#include "dvpf/estimator/perception_node.hpp"
#include "dvpf/io/log.hpp"
#include "dvpf/io/stop_signal.hpp"
#include "dvpf/node/node_support.hpp"
#include "dvpf/transport/factory.hpp"

namespace est = dvpf::estimator;
namespace node = dvpf::node;

int main(int argc, char** argv) {
  return node::node_main(
      "dvpf_perception",
      "Bins camera point clouds (dvpf/camera/cloud) into occupancy voxel grids on the x, y, z "
      "axes of the planning lattice (dvpf/perception/voxels). NaN points are dropped and "
      "counted; clouds above max_points are rejected.",
      argc, argv, [](const node::NodeCommandLine& cl) {
        est::PerceptionParams p = est::load_perception_params(cl.params_file);
        const auto popts = cl.participant_options(p.common);
        if (cl.print_params) {
          std::cout << est::to_yaml(p);
          return 0;
        }
        auto participant = dvpf::transport::make_participant(popts);
        int status = 0;
        {
          const auto clock = node::make_node_clock(p.common, *participant);
          est::PerceptionNode node(p, *participant);
          node::HeartbeatPublisher hb(
              *participant, p.common.node_name, p.common.heartbeat_hz,
              [&] {
                const auto s = node.stats();
                return std::pair{
                    s.clouds_rejected > 0 ? dvpf::msg::Health::kWarn : dvpf::msg::Health::kOk,
                    "clouds " + std::to_string(s.clouds_received) + ", rejected " +
                        std::to_string(s.clouds_rejected)};
              },
              *clock);
          dvpf::io::log_info("perception running on ", popts.name, " (", participant->vendor(),
                             ", domain ", participant->domain_id(), "); Ctrl-C to stop");
          node::wait_for_stop();
          const auto s = node.stats();
          dvpf::io::log_info(
              "stopped by signal ", dvpf::io::stop_signal(), ": clouds ", s.clouds_received,
              " (rejected ", s.clouds_rejected, "), points ", s.points_received, " (non-finite ",
              s.points_non_finite, ", outside ", s.points_outside, "), grids ", s.grids_published,
              ", publish failures ", s.publish_failures, ", heartbeats ", hb.published());
        }
        return status;
      });
}
