// dvpf_vehicle_link: the simulator behind DDS topics (see vehicle_link_node.hpp, topics.hpp).
#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <string>
#include <utility>

#include "dvpf/io/log.hpp"
#include "dvpf/io/stop_signal.hpp"
#include "dvpf/node/node_support.hpp"
#include "dvpf/sim/world_io.hpp"
#include "dvpf/transport/factory.hpp"
#include "dvpf/transport/topics.hpp"
#include "dvpf/vehicle_link/params.hpp"
#include "dvpf/vehicle_link/sim_backend.hpp"
#include "dvpf/vehicle_link/vehicle_link_node.hpp"

namespace vl = dvpf::vehicle_link;
namespace io = dvpf::io;
namespace node = dvpf::node;

namespace {

vl::SimBackendConfig backend_config(const vl::VehicleLinkParams& p) {
  vl::SimBackendConfig c;
  if (!p.world_file.empty()) c.simulator.world = dvpf::sim::load_world(p.world_file);
  c.simulator.mocap = p.mocap;
  c.simulator.seed = p.seed;
  c.simulator.initial_p_W_m = Eigen::Vector3d(p.initial_x_m, p.initial_y_m, p.initial_z_m);
  c.simulator.initial_yaw_rad = p.initial_yaw_rad;
  c.simulator.start_hovering = p.start == vl::StartMode::kHovering;
  // Commands beyond the watchdog's limits are rejected; the controller must not clip below.
  c.simulator.controller.max_speed_xy_mps =
      std::max(c.simulator.controller.max_speed_xy_mps, p.watchdog.max_speed_xy_mps);
  c.simulator.controller.max_speed_z_mps =
      std::max(c.simulator.controller.max_speed_z_mps, p.watchdog.max_speed_z_mps);
  c.simulator.controller.max_yaw_rate_radps =
      std::max(c.simulator.controller.max_yaw_rate_radps, p.watchdog.max_yaw_rate_radps);
  if (p.camera_rate_hz > 0.0) c.camera = p.camera;
  return c;
}

int run(const node::NodeCommandLine& cl) {
  vl::VehicleLinkParams params;
  if (!cl.params_file.empty()) params = vl::load_params(cl.params_file);
  // The deployment's fence (dvpf_launch sets it from the deployment file) wins over the file.
  if (const char* fence = std::getenv("DVPF_GEOFENCE"); fence != nullptr && *fence != '\0') {
    vl::apply_geofence_box(fence, "DVPF_GEOFENCE", params);
  }
  const dvpf::transport::ParticipantOptions popts = cl.participant_options(params.common);
  if (params.common.use_sim_time) {
    throw node::ParamsError(std::string("--use-sim-time / DVPF_USE_SIM_TIME: the vehicle link is "
                                        "a time source (its stamps are its backend's time); it "
                                        "cannot follow ") +
                            dvpf::topics::kClock);
  }
  if (cl.print_params) {
    std::cout << vl::to_yaml(params);
    return 0;
  }

  vl::SimBackendConfig config = backend_config(params);
  if (params.geofence_from_arena) {  // no box given: the simulated world's arena
    const dvpf::sim::ArenaBounds& a = config.simulator.world.arena;
    params.geofence.min_m = {a.min_m.x(), a.min_m.y(), a.min_m.z()};
    params.geofence.max_m = {a.max_m.x(), a.max_m.y(), a.max_m.z()};
  }
  auto participant = dvpf::transport::make_participant(popts);
  vl::VehicleLinkNode link(params, std::make_unique<vl::SimBackend>(std::move(config)),
                           *participant);
  link.start(vl::StampClock::kSystemAtStart);
  io::log_info("running (time scale ", params.time_scale, ", step ", params.step_period_s * 1e3,
               " ms, camera ", params.camera_rate_hz, " Hz); Ctrl-C to stop");
  node::wait_for_stop(std::chrono::seconds(10), [&] {
    const vl::NodeStats s = link.stats();
    io::log_debug("sim ", s.sim_time_ns * 1e-9, " s, rtf ", s.real_time_factor, ", poses ",
                  s.poses_published, ", commands ", s.commands_accepted, "/", s.commands_received,
                  ", failsafe ", vl::to_string(s.failsafe));
  });
  link.stop();
  const vl::NodeStats s = link.stats();
  if (s.command_apply_samples > 0) {
    io::log_info("command arrival -> backend: median ", s.command_apply_median_us, " us, p99 ",
                 s.command_apply_p99_us, " us over ", s.command_apply_samples,
                 " commands (50 us bins)");
  }
  io::log_info("stopped by signal ", io::stop_signal(), ": sim ", s.sim_time_ns * 1e-9,
               " s in wall ", s.steady_elapsed_ns * 1e-9, " s (real-time factor ",
               s.real_time_factor, ", longest step ", s.max_step_steady_ms, " ms, lagging steps ",
               s.lagging_steps, ", longest cloud render ", s.max_cloud_render_ms, " ms / publish ",
               s.max_cloud_publish_ms, " ms); poses ", s.poses_published, ", statuses ",
               s.statuses_published, ", clouds ", s.clouds_published, " (", s.clouds_skipped,
               " skipped), commands ", s.commands_accepted, " accepted (", s.commands_saturated,
               " saturated) / ", s.commands_rejected, " rejected / ", s.commands_stale, " stale / ",
               s.commands_ignored, " ignored / ", s.commands_dropped, " dropped, geofence events ",
               s.geofence_events, " (", s.geofence_limited_steps, " steps limited, ",
               s.geofence_breaches, " breaches), failsafe events ", s.failsafe_events,
               ", command deadlines missed ", s.command_deadlines_missed, ", publish failures ",
               s.publish_failures, ", backend errors ", s.backend_errors);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return node::node_main(
      "dvpf_vehicle_link",
      "Runs the quadrotor simulator in (scaled) real time behind DDS topics: publishes the pose "
      "(100 Hz), vehicle status, heartbeat and camera clouds; takes velocity commands through a "
      "watchdog that holds position when commands stop and lands after a timeout. It is a time "
      "source: --use-sim-time is refused.",
      argc, argv, run);
}
