// dvpf_planner: policy field + belief (or pose) -> velocity commands (see planner_node.hpp).
#include <iostream>

#include "dvpf/io/log.hpp"
#include "dvpf/io/stop_signal.hpp"
#include "dvpf/node/node_support.hpp"
#include "dvpf/planner/planner_node.hpp"
#include "dvpf/transport/factory.hpp"

namespace node = dvpf::node;
namespace pl = dvpf::planner;

int main(int argc, char** argv) {
  std::string mode_override;
  std::string demo_override;
  return node::node_main(
      "dvpf_planner",
      "Turns the latched policy field (dvpf/model/policy_field) and the belief "
      "(dvpf/belief/sparse) or the pose (dvpf/vehicle/pose) into velocity commands "
      "(dvpf/vehicle/cmd_vel). Modes: dvpf (learned vector policy field, QMDP over the belief), "
      "vanilla (discrete argmax baseline), expert (circle expert; writes the flown demonstration "
      "to demo_file).",
      argc, argv,
      [&](const node::NodeCommandLine& cl) {
        pl::PlannerParams p = pl::load_planner_params(cl.params_file);
        if (!mode_override.empty() || !demo_override.empty()) {
          // Overrides go through the YAML path (one rule set, e.g. input: auto).
          YAML::Node root = YAML::Load(node::read_text_file_or_empty(cl.params_file));
          if (root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
          if (!mode_override.empty()) root["mode"] = mode_override;
          if (!demo_override.empty()) {
            root["demo_file"] = std::filesystem::absolute(demo_override).string();
          }
          const std::filesystem::path file(cl.params_file);
          p = pl::parse_planner_params(
              YAML::Dump(root), file.empty() ? "<command line>" : file.string(),
              file.empty() ? std::filesystem::current_path() : file.parent_path());
        }
        const auto popts = cl.participant_options(p.common);
        if (cl.print_params) {
          std::cout << pl::to_yaml(p);
          return 0;
        }
        auto participant = dvpf::transport::make_participant(popts);
        {
          const auto clock = node::make_node_clock(p.common, *participant);
          pl::PlannerNode node(p, *participant);
          node::HeartbeatPublisher hb(
              *participant, p.common.node_name, p.common.heartbeat_hz,
              [&] {
                const auto s = node.stats();
                const bool waiting = p.planner.mode != pl::PlannerMode::kExpert &&
                                     s.field_version == 0 && s.planner.fields_accepted == 0;
                return std::pair{
                    waiting ? dvpf::msg::Health::kWarn : dvpf::msg::Health::kOk,
                    std::string("mode ") + pl::to_string(p.planner.mode) +
                        (waiting ? ", waiting for a policy field" : "") + ", commands " +
                        std::to_string(s.commands_published) + ", rejected inputs " +
                        std::to_string(s.inputs_rejected) + ", gated inputs " +
                        std::to_string(s.planner.inputs_gated) + ", field " +
                        std::to_string(s.field_version) +
                        (s.pending_version != 0 ? " (pending " + std::to_string(s.pending_version) +
                                                      ", " + pl::to_string(p.field_update) + ")"
                                                : std::string()) +
                        ", fields rejected " + std::to_string(s.fields_rejected) +
                        (s.expert_done ? ", expert flight done" : "")};
              },
              *clock);
          dvpf::io::log_info("planner running in mode ", pl::to_string(p.planner.mode), " on ",
                             p.input == pl::PlannerInput::kPose ? "poses" : "beliefs", " (",
                             participant->vendor(), ", domain ", participant->domain_id(),
                             "); Ctrl-C to stop");
          node::wait_for_stop();
          const auto s = node.stats();
          dvpf::io::log_info(
              "stopped by signal ", dvpf::io::stop_signal(), ": inputs ", s.inputs_received,
              " (rejected ", s.inputs_rejected, ", throttled ", s.inputs_throttled, "), fields ",
              s.fields_received, " (rejected ", s.fields_rejected, ", by a field check ",
              s.fields_check_failed, "; installed ", s.fields_installed, ", held pending ",
              s.fields_pending, ", superseded ", s.fields_superseded, ", discarded ",
              s.fields_discarded, "), commands ", s.commands_published, ", publish failures ",
              s.publish_failures, ", waiting for a field ", s.planner.waiting_for_field,
              ", belief fallbacks ", s.planner.belief_fallbacks, ", bad inputs ",
              s.planner.bad_inputs, ", gated inputs ", s.planner.inputs_gated, " (stream switches ",
              s.planner.input_switches, "), demo rows ", s.demo_rows, ", heartbeats ",
              hb.published(), "; shaped to the vehicle limits ", s.planner.commands_shaped,
              " (translation scaled ", s.planner.translation_scaled, ", yaw rate clamped ",
              s.planner.yaw_clamped, ", acceleration limited ", s.planner.accel_limited, ")");
        }
        return 0;
      },
      [&](dvpf::io::ArgParser& parser) {
        parser.option("--mode", "MODE", "dvpf | vanilla | expert (overrides the params file)",
                      &mode_override);
        parser.option("--demo-file", "FILE.csv",
                      "expert mode: write the flown demonstration here (overrides demo_file)",
                      &demo_override);
      });
}
