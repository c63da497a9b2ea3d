// dvpf_command_latency: measures pose -> velocity-command latency of a running system.
//
// Subscribes the vehicle pose and the velocity command in one process; the planner stamps each
// command with the stamp of the pose it was computed from (through the belief tracker's
// belief), so latency = (command received) - (that pose received), both on this process's
// steady clock. This is the path vehicle link -> belief tracker -> planner -> command topic,
// minus the pose's own hop to this probe (one loopback hop, about the ddsperf one-way time).
// It also subscribes the belief (stamped with the pose it corrected with) and splits the path
// into its hops: pose -> belief (the tracker's filter step and its DDS hop) and belief ->
// command (the planner's compute and its hop); with the planner on poses there are no beliefs
// and only the end-to-end row is printed.
#include <chrono>
#include <cstdio>
#include <iostream>
#include <mutex>
#include <thread>

#include "dvpf/core/duration.hpp"
#include "dvpf/io/log.hpp"
#include "dvpf/io/stop_signal.hpp"
#include "dvpf/latency/latency.hpp"
#include "dvpf/node/node_support.hpp"
#include "dvpf/transport/factory.hpp"
#include "dvpf/transport/topics.hpp"

namespace node = dvpf::node;
namespace lat = dvpf::latency;

namespace {
std::int64_t steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}
}  // namespace

int main(int argc, char** argv) {
  double duration_s = 10.0;
  double warmup_s = 1.0;
  return node::node_main(
      "dvpf_command_latency",
      "Measures the pose -> velocity-command latency of a running vehicle link, belief tracker "
      "and planner (commands carry the stamp of their pose) and prints median / p90 / p99.",
      argc, argv,
      [&](const node::NodeCommandLine& cl) {
        node::CommonParams common = node::CommonParams::named("command_latency");
        const auto popts = cl.participant_options(common);
        auto participant = dvpf::transport::make_participant(popts);
        std::mutex mutex;
        lat::LatencyMatcher matcher;
        const std::int64_t start_ns = steady_ns();
        const std::int64_t warm = dvpf::core::to_nanos(warmup_s);
        std::uint64_t poses = 0, beliefs = 0;
        {
          dvpf::transport::SubscriberOptions<dvpf::msg::PoseStamped> po;
          po.on_message = [&](const dvpf::msg::PoseStamped& m) {
            const std::int64_t now = steady_ns();
            std::lock_guard lock(mutex);
            ++poses;
            if (now - start_ns >= warm) matcher.on_pose(m.header.stamp_ns, now);
          };
          dvpf::transport::SubscriberOptions<dvpf::msg::SparseBelief> bo;
          bo.on_message = [&](const dvpf::msg::SparseBelief& m) {
            const std::int64_t now = steady_ns();
            std::lock_guard lock(mutex);
            ++beliefs;
            matcher.on_belief(m.header.stamp_ns, now);
          };
          dvpf::transport::SubscriberOptions<dvpf::msg::VelocityCommand> co;
          co.on_message = [&](const dvpf::msg::VelocityCommand& m) {
            const std::int64_t now = steady_ns();
            std::lock_guard lock(mutex);
            matcher.on_command(m.header.stamp_ns, now);
          };
          auto pose_sub = participant->create_subscriber<dvpf::msg::PoseStamped>(
              dvpf::topics::kPose, dvpf::topics::pose_qos(), po);
          auto belief_sub = participant->create_subscriber<dvpf::msg::SparseBelief>(
              dvpf::topics::kBelief, dvpf::topics::pose_qos(), bo);
          auto cmd_sub = participant->create_subscriber<dvpf::msg::VelocityCommand>(
              dvpf::topics::kVelocityCommand, dvpf::topics::command_qos(), co);
          const auto end = std::chrono::steady_clock::now() + dvpf::core::to_duration(duration_s);
          while (!dvpf::io::stop_requested() && std::chrono::steady_clock::now() < end) {
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
          }
        }
        std::lock_guard lock(mutex);
        const lat::LatencySummary s = lat::summarize_latencies(matcher.latencies_us());
        std::printf(
            "pose->command latency (%s, domain %d): samples %zu, median %.1f us, p90 %.1f us, "
            "p99 %.1f us, min %.1f us, max %.1f us; poses %llu, beliefs %llu, unmatched "
            "commands %llu\n",
            participant->vendor().c_str(), participant->domain_id(), s.samples, s.median_us,
            s.p90_us, s.p99_us, s.min_us, s.max_us, static_cast<unsigned long long>(poses),
            static_cast<unsigned long long>(beliefs),
            static_cast<unsigned long long>(matcher.unmatched()));
        // The budget per hop (each includes one DDS hop; the probe's own hops cancel). Worded
        // apart from the summary line above ("n", "p50"), which scripts parse.
        const auto row = [](const char* hop, const lat::LatencySummary& h) {
          std::printf("  hop %-36s n %zu, p50 %.1f, p90 %.1f, p99 %.1f, max %.1f (us)\n", hop,
                      h.samples, h.median_us, h.p90_us, h.p99_us, h.max_us);
        };
        if (!matcher.pose_to_belief_us().empty()) {
          row("pose -> belief (tracker + DDS):",
              lat::summarize_latencies(matcher.pose_to_belief_us()));
          row("belief -> command (planner + DDS):",
              lat::summarize_latencies(matcher.belief_to_command_us()));
        }
        return s.samples > 0 ? 0 : 3;
      },
      [&](dvpf::io::ArgParser& parser) {
        parser.option("--duration-s", "S", "measurement time (default 10)", &duration_s);
        parser.option("--warmup-s", "S", "ignore poses of the first S seconds (default 1)",
                      &warmup_s);
      });
}
