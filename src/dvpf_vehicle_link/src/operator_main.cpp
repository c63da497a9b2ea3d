// dvpf_operator: sends one operator command (arm, takeoff, land, hold, resume, estop, disarm)
// to the vehicle link over DDS (service dvpf/vehicle/operator) and prints its answer. Exit 0:
// accepted; 1: refused (the reason is printed); 2: usage; 3: no vehicle link answered in time.
#include <chrono>
#include <cmath>
#include <iostream>
#include <map>
#include <optional>
#include <string>

#include "dvpf/io/args.hpp"
#include "dvpf/io/log.hpp"
#include "dvpf/node/node_support.hpp"
#include "dvpf/transport/factory.hpp"
#include "dvpf/transport/host.hpp"
#include "dvpf/transport/service.hpp"
#include "dvpf/transport/topics.hpp"

namespace node = dvpf::node;
namespace msg = dvpf::msg;
namespace transport = dvpf::transport;

namespace {

constexpr int kTimedOut = 3;

const std::map<std::string, msg::OperatorCommand>& commands() {
  static const std::map<std::string, msg::OperatorCommand> m = {
      {"hold", msg::OperatorCommand::kHold},           {"arm", msg::OperatorCommand::kArm},
      {"takeoff", msg::OperatorCommand::kTakeOff},     {"land", msg::OperatorCommand::kLand},
      {"estop", msg::OperatorCommand::kEmergencyStop}, {"resume", msg::OperatorCommand::kResume},
      {"disarm", msg::OperatorCommand::kDisarm},
  };
  return m;
}

const char* mode_name(std::uint8_t mode) {
  static const char* names[] = {"idle", "armed", "flying", "hold", "landing", "landed", "error"};
  return mode <= msg::kVehicleModeMax ? names[mode] : "unknown";
}

}  // namespace

int main(int argc, char** argv) {
  std::string command;
  double height_m = 1.0;
  std::string operator_name = transport::default_operator_name();
  double timeout_s = 10.0;
  return node::node_main(
      "dvpf_operator",
      "Sends one operator command to the vehicle link (dvpf/vehicle/operator) and prints its "
      "answer and the vehicle mode after it. hold: hold the position, the planner's commands "
      "no longer fly; resume: the planner flies again (only commands sent after the resume); "
      "takeoff: climb to --height-m (on the ground, armed); land: land where it is (latched); "
      "estop: EMERGENCY STOP, motors off at once wherever the vehicle is (it falls; latched "
      "until disarm); arm / disarm: on the ground. Exit 0 accepted, 1 refused, 3 no answer.",
      argc, argv,
      [&](const node::NodeCommandLine& cl) {
        const auto it = commands().find(command);
        if (it == commands().end()) {
          throw dvpf::io::UsageError(
              "--command: '" + command +
              "': must be hold, resume, takeoff, land, estop, arm or disarm");
        }
        if (!(timeout_s > 0.0)) throw dvpf::io::UsageError("--timeout-s: must be > 0");
        if (it->second == msg::OperatorCommand::kTakeOff && !std::isfinite(height_m)) {
          throw dvpf::io::UsageError("--height-m: must be finite");
        }
        node::CommonParams common = node::CommonParams::named("dvpf_operator");
        const auto popts = cl.participant_options(common);
        if (cl.print_params) {
          std::cout << node::common_to_yaml(common) << "command: " << command
                    << "\nheight_m: " << height_m << "\noperator: " << operator_name
                    << "\ntimeout_s: " << timeout_s << "\n";
          return 0;
        }
        auto participant = transport::make_participant(popts);
        transport::ServiceClient<msg::OperatorRequest, msg::OperatorReply> client(
            *participant, dvpf::topics::kOperatorService);
        const auto timeout = std::chrono::duration_cast<transport::Duration>(
            std::chrono::duration<double>(timeout_s));
        if (!client.wait_for_server(timeout)) {
          dvpf::io::log_error("no vehicle link answered on ", dvpf::topics::kOperatorService, " (",
                              participant->vendor(), ", domain ", participant->domain_id(),
                              ") within ", timeout_s, " s");
          return kTimedOut;
        }
        // The link refuses a request stamped too long ago (stale). One written while the
        // link's reader had not yet matched this writer (each side discovers the other on its
        // own) is delivered late from the writer's history and refused so: it was not
        // executed, and is sent again, stamped anew (at most kAttempts times).
        constexpr int kAttempts = 3;
        std::optional<msg::OperatorReply> reply;
        for (int attempt = 1; attempt <= kAttempts; ++attempt) {
          msg::OperatorRequest rq;
          rq.header.stamp_ns = node::system_now_ns();
          rq.header.frame_id = "world";
          rq.command = static_cast<std::uint8_t>(it->second);
          rq.height_m = height_m;
          rq.operator_name = operator_name;
          const std::uint64_t id = client.send(rq);
          if (id == 0) {
            dvpf::io::log_error("the request could not be published");
            return 1;
          }
          reply = client.wait_reply(id, timeout);
          if (!reply) {
            dvpf::io::log_error("the vehicle link did not answer '", command, "' within ",
                                timeout_s, " s");
            return kTimedOut;
          }
          if (reply->accepted || reply->message.rfind("stale request", 0) != 0) break;
          if (attempt < kAttempts) {
            dvpf::io::log_warn("the request reached the vehicle link late and was refused (",
                               reply->message, "); sending it again");
          }
        }
        std::cout << (reply->accepted ? "accepted" : "REFUSED") << ": " << command << ": "
                  << reply->message << " (vehicle mode " << mode_name(reply->mode) << ")\n";
        return reply->accepted ? 0 : 1;
      },
      [&](dvpf::io::ArgParser& p) {
        p.option("--command", "NAME", "hold | resume | takeoff | land | estop | arm | disarm",
                 &command)
            .required();
        p.option("--height-m", "H", "takeoff: height above the floor, metres (default 1)",
                 &height_m);
        p.option("--operator", "NAME", "who asks (logged by the vehicle link; default user@host)",
                 &operator_name);
        p.option("--timeout-s", "S", "wait this long for the vehicle link (default 10)",
                 &timeout_s);
      });
}
