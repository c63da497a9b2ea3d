// dvpf_learner_client: sends one request to a running dvpf_learner_service over DDS (e.g. from
// a ground station), prints its progress and the reply's metrics, exits 0 on success.
#include <chrono>
#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include "dvpf/io/args.hpp"
#include "dvpf/io/log.hpp"
#include "dvpf/io/stop_signal.hpp"
#include "dvpf/node/node_support.hpp"
#include "dvpf/transport/factory.hpp"
#include "dvpf/transport/service.hpp"
#include "dvpf/transport/topics.hpp"

namespace node = dvpf::node;
namespace msg = dvpf::msg;
namespace transport = dvpf::transport;

namespace {

// Exit status for "no reply in time" (no server, or the job outlived --timeout).
constexpr int kTimedOut = 3;

struct ClientParams {
  node::CommonParams common = node::CommonParams::named("dvpf_learner_client");
  double timeout_s = 3600.0;       ///< for the reply
  double server_timeout_s = 20.0;  ///< to discover the service
};

ClientParams load_client_params(const std::string& path) {
  ClientParams p;
  if (path.empty()) return p;
  const node::YamlReader r(path);
  const YAML::Node root = r.load(node::read_text_file(path));
  if (root.IsNull()) return p;
  auto keys = node::YamlReader::common_keys();
  keys.insert({"timeout_s", "server_timeout_s"});
  r.check_keys(root, "", keys);
  r.get_common(root, &p.common);
  r.get(root, "", "timeout_s", &p.timeout_s);
  r.get(root, "", "server_timeout_s", &p.server_timeout_s);
  if (!(p.timeout_s > 0.0)) r.fail("timeout_s", "must be > 0");
  if (!(p.server_timeout_s > 0.0)) r.fail("server_timeout_s", "must be > 0");
  return p;
}

transport::Duration seconds(double s) {
  return std::chrono::duration_cast<transport::Duration>(std::chrono::duration<double>(s));
}

}  // namespace

int main(int argc, char** argv) {
  std::string kind, output_dir;
  std::vector<std::string> demos, params;
  double timeout_s = std::nan(""), server_timeout_s = std::nan("");  // NaN: not given
  return node::node_main(
      "dvpf_learner_client",
      "Sends one request to dvpf_learner_service (dvpf/learner/request) and waits for its\n"
      "reply: learn transition kernels, learn rewards (DVPF and vanilla), or plan (Table 2).\n"
      "Demonstration paths (CSV files or dvpf_bag folders) are read by the service, so they\n"
      "must be valid on its host.\n"
      "Prints the service's progress and the reply's metrics. Exit status: 0 success,\n"
      "1 the service failed the request (its message is printed), 2 usage, 3 no reply in\n"
      "time (no service found, or the job outlived --timeout).",
      argc, argv,
      [&](const node::NodeCommandLine& cl) {
        ClientParams p = load_client_params(cl.params_file);
        if (!std::isnan(timeout_s)) p.timeout_s = timeout_s;
        if (!std::isnan(server_timeout_s)) p.server_timeout_s = server_timeout_s;
        if (!(p.timeout_s > 0.0) || !(p.server_timeout_s > 0.0)) {
          throw dvpf::io::UsageError("--timeout and --server-timeout must be > 0");
        }
        msg::LearnerRequest req;
        if (kind == "transition") {
          req.kind = static_cast<std::uint8_t>(msg::LearnerRequestKind::kLearnTransition);
        } else if (kind == "reward") {
          req.kind = static_cast<std::uint8_t>(msg::LearnerRequestKind::kLearnReward);
        } else if (kind == "plan") {
          req.kind = static_cast<std::uint8_t>(msg::LearnerRequestKind::kPlan);
        } else {
          throw dvpf::io::UsageError("--kind: '" + kind + "': must be transition, reward or plan");
        }
        req.demonstration_files = demos;
        req.output_dir = output_dir;
        for (const std::string& kv : params) {
          const std::size_t eq = kv.find('=');
          if (eq == std::string::npos || eq == 0) {
            throw dvpf::io::UsageError("--param: '" + kv + "': expected KEY=VALUE");
          }
          req.parameters.push_back({kv.substr(0, eq), kv.substr(eq + 1)});
        }
        const auto popts = cl.participant_options(p.common);
        if (cl.print_params) {
          std::cout << node::common_to_yaml(p.common) << "timeout_s: " << p.timeout_s
                    << "\nserver_timeout_s: " << p.server_timeout_s << "\n";
          return 0;
        }
        auto participant = transport::make_participant(popts);
        auto progress = participant->create_subscriber<msg::LearnerProgress>(
            transport::progress_topic(dvpf::topics::kLearnerService),
            dvpf::topics::learner_progress_qos());
        transport::ServiceClient<msg::LearnerRequest, msg::LearnerReply> client(
            *participant, dvpf::topics::kLearnerService);
        dvpf::io::log_info("looking for ", dvpf::topics::kLearnerService, " on ",
                           participant->vendor(), " domain ", participant->domain_id());
        if (!client.wait_for_server(seconds(p.server_timeout_s))) {
          dvpf::io::log_error("no learner service answered within ", p.server_timeout_s, " s");
          return kTimedOut;
        }
        // Match the progress writer before sending (its history is transient local, so lines
        // written before the service's side matched still arrive).
        if (!progress->wait_for_publishers(1, seconds(p.server_timeout_s))) {
          dvpf::io::log_warn("the service's progress topic did not match: no progress shown");
        }
        const std::uint64_t id = client.send(req);
        if (id == 0) {
          dvpf::io::log_error("the request could not be published");
          return 1;
        }
        dvpf::io::log_info("sent ", kind, " request ", id, " (", demos.size(),
                           " demonstration files)");
        const auto deadline = std::chrono::steady_clock::now() + seconds(p.timeout_s);
        const auto show = [&](const msg::LearnerProgress& pr) {
          if (pr.correlation.client_id != client.client_id() || pr.correlation.request_id != id) {
            return;
          }
          dvpf::io::log_info("progress ", static_cast<int>(100.0F * pr.fraction), "% ", pr.stage,
                             " (iteration ", pr.iteration, ", loss ", pr.loss, ")");
        };
        for (;;) {
          while (auto pr = progress->take()) show(*pr);
          if (auto reply = client.wait_reply(id, std::chrono::milliseconds(200))) {
            // Progress written before the reply travels on its own topic: show what is still
            // on the way (bounded: stops at the first 100 ms without any).
            while (auto pr = progress->wait_take(std::chrono::milliseconds(100))) show(*pr);
            if (!reply->success) {
              dvpf::io::log_error("request failed (code ", reply->error_code,
                                  "): ", reply->error_message);
              return 1;
            }
            std::cout << "result: " << reply->result_path << "\n";
            for (const msg::Metric& m : reply->metrics) {
              std::cout << m.name << ": " << m.value << "\n";
            }
            return 0;
          }
          if (dvpf::io::stop_requested()) {
            dvpf::io::log_info("stopped by signal ", dvpf::io::stop_signal(),
                               " before the reply (the service keeps working on it)");
            return 0;
          }
          if (std::chrono::steady_clock::now() >= deadline) {
            dvpf::io::log_error("no reply within ", p.timeout_s, " s");
            return kTimedOut;
          }
        }
      },
      [&](dvpf::io::ArgParser& ap) {
        ap.option("--kind", "KIND", "transition, reward or plan", &kind).required();
        ap.list("--demos", "FILE|BAG",
                "demonstration CSV files or dvpf_bag folders BAG[:POSE_TOPIC[,COMMAND_TOPIC]] "
                "(paths on the service's host)",
                &demos);
        ap.option("--output-dir", "DIR", "where the service writes (default: its output_dir)",
                  &output_dir);
        ap.list("--param", "KEY=VALUE",
                "request parameters, e.g. epochs=10 gamma=0.9 transition=m.dvpf field=vanilla",
                &params);
        ap.option("--timeout", "S", "seconds to wait for the reply (default 3600)", &timeout_s);
        ap.option("--server-timeout", "S", "seconds to wait for the service (default 20)",
                  &server_timeout_s);
      });
}
