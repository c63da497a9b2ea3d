// dvpf_field_approve: an operator's decision on the policy field a planner holds pending
// (planner parameter field_update: operator): sends one msg::FieldApproval on the planner's
// approval service (dvpf/planner/field_approval) and prints the answer (flying and pending
// versions after it). Exit 0: carried out; 1: refused (the reason is printed, e.g. another
// version is pending); 2: usage; 3: no planner answered in time.
#include <chrono>
#include <iostream>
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

}  // namespace

int main(int argc, char** argv) {
  std::uint64_t version = 0;
  bool reject = false;
  std::string operator_name = transport::default_operator_name();
  double timeout_s = 10.0;
  return node::node_main(
      "dvpf_field_approve",
      "Approves (or with --reject discards) the policy field version a planner holds pending "
      "(planner parameter field_update: operator) on dvpf/planner/field_approval and prints the "
      "answer. The planner logs the pending version and its provenance (learner version, "
      "demonstrations) when it arrives. Exit 0 carried out, 1 refused, 3 no answer.",
      argc, argv,
      [&](const node::NodeCommandLine& cl) {
        if (version == 0) throw dvpf::io::UsageError("--version: must be >= 1");
        if (!(timeout_s > 0.0)) throw dvpf::io::UsageError("--timeout-s: must be > 0");
        node::CommonParams common = node::CommonParams::named("dvpf_field_approve");
        const auto popts = cl.participant_options(common);
        if (cl.print_params) {
          std::cout << node::common_to_yaml(common) << "version: " << version
                    << "\napprove: " << (reject ? "false" : "true")
                    << "\noperator: " << operator_name << "\ntimeout_s: " << timeout_s << "\n";
          return 0;
        }
        auto participant = transport::make_participant(popts);
        transport::ServiceClient<msg::FieldApproval, msg::FieldApprovalReply> client(
            *participant, dvpf::topics::kFieldApprovalService);
        const auto timeout = std::chrono::duration_cast<transport::Duration>(
            std::chrono::duration<double>(timeout_s));
        if (!client.wait_for_server(timeout)) {
          dvpf::io::log_error("no planner answered on ", dvpf::topics::kFieldApprovalService, " (",
                              participant->vendor(), ", domain ", participant->domain_id(),
                              ") within ", timeout_s, " s (is its field_update operator?)");
          return kTimedOut;
        }
        msg::FieldApproval rq;
        rq.header.stamp_ns = node::system_now_ns();
        rq.header.frame_id = "world";
        rq.version = version;
        rq.approve = !reject;
        rq.operator_name = operator_name;
        const std::uint64_t id = client.send(rq);
        if (id == 0) {
          dvpf::io::log_error("the request could not be published");
          return 1;
        }
        const std::optional<msg::FieldApprovalReply> reply = client.wait_reply(id, timeout);
        if (!reply) {
          dvpf::io::log_error("the planner did not answer within ", timeout_s, " s");
          return kTimedOut;
        }
        std::cout << (reply->accepted ? "accepted" : "REFUSED") << ": "
                  << (reject ? "discard" : "approve") << " version " << version << ": "
                  << reply->message << " (flying " << reply->flying_version << ", pending "
                  << reply->pending_version << ")\n";
        return reply->accepted ? 0 : 1;
      },
      [&](dvpf::io::ArgParser& p) {
        p.option("--version", "N", "the pending field's version", &version).required();
        p.flag("--reject", "discard the pending field instead of approving it", &reject);
        p.option("--operator", "NAME", "who decides (logged by the planner; default user@host)",
                 &operator_name);
        p.option("--timeout-s", "S", "wait this long for the planner (default 10)", &timeout_s);
      });
}
