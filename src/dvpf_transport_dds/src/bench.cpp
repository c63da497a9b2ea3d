// dvpf_transport_bench: one-way latency of PoseStamped between two participants of this
// process over the loopback network (the stamp is a steady-clock time, so both ends share the
// clock). Usage:
//   dvpf_transport_bench [--pub cyclonedds|fastdds] [--sub cyclonedds|fastdds]
//                        [--count N] [--rate-hz R] [--best-effort] [--domain-id D]
//                        [--role both|pub|sub]
// With --role pub / --role sub the two ends run in separate processes (start sub first); the
// steady clock is system-wide, so one-way latency stays measurable on one host. With both
// ends in one process, Cyclone DDS short-circuits delivery inside the process.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "dvpf/transport/factory.hpp"

namespace {

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace

int main(int argc, char** argv) {
  using namespace dvpf;
  using namespace std::chrono_literals;
  transport::Vendor pub_vendor = transport::Vendor::kCycloneDds;
  transport::Vendor sub_vendor = transport::Vendor::kCycloneDds;
  int count = 2000;
  double rate_hz = 1000.0;
  int domain = 150;
  bool best_effort = false;
  std::string role = "both";
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      auto next = [&]() -> std::string {
        if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
        return argv[++i];
      };
      if (a == "--pub") {
        pub_vendor = transport::parse_vendor(next());
      } else if (a == "--sub") {
        sub_vendor = transport::parse_vendor(next());
      } else if (a == "--count") {
        count = std::stoi(next());
      } else if (a == "--rate-hz") {
        rate_hz = std::stod(next());
      } else if (a == "--domain-id") {
        domain = std::stoi(next());
      } else if (a == "--role") {
        role = next();
      } else if (a == "--best-effort") {
        best_effort = true;
      } else {
        std::fprintf(stderr,
                     "usage: %s [--pub V] [--sub V] [--count N] [--rate-hz R] [--best-effort] "
                     "[--domain-id D]   (V: cyclonedds, fastdds, inprocess)\n",
                     argv[0]);
        return a == "--help" ? 0 : 2;
      }
    }
    transport::ParticipantOptions po{pub_vendor, domain, "bench_pub"};
    transport::ParticipantOptions so{sub_vendor, domain, "bench_sub"};
    const bool run_pub = role != "sub";
    const bool run_sub = role != "pub";
    std::unique_ptr<transport::Participant> pp;
    std::unique_ptr<transport::Participant> sp;
    if (run_pub) pp = transport::make_participant(po);
    if (run_sub) sp = transport::make_participant(so);
    const transport::Qos qos =
        best_effort ? transport::Qos::sensor(10) : transport::Qos::status(10);
    std::mutex mutex;
    std::vector<double> lat_us;
    lat_us.reserve(static_cast<std::size_t>(count));
    transport::SubscriberOptions<msg::PoseStamped> opt;
    opt.on_message = [&](const msg::PoseStamped& p) {
      const double us = static_cast<double>(now_ns() - p.header.stamp_ns) * 1e-3;
      std::lock_guard lock(mutex);
      lat_us.push_back(us);
    };
    std::unique_ptr<transport::Subscriber<msg::PoseStamped>> sub;
    std::unique_ptr<transport::Publisher<msg::PoseStamped>> pub;
    if (run_sub) sub = sp->create_subscriber<msg::PoseStamped>("dvpf/bench/pose", qos, opt);
    if (run_pub) pub = pp->create_publisher<msg::PoseStamped>("dvpf/bench/pose", qos);
    if ((pub && !pub->wait_for_subscribers(1, 30s)) || (sub && !sub->wait_for_publishers(1, 30s))) {
      std::fprintf(stderr, "no match within 30 s\n");
      return 1;
    }
    if (!run_pub) {  // subscriber only: wait until the publisher is gone
      while (sub->matched_publishers() > 0) std::this_thread::sleep_for(10ms);
    } else {
      std::this_thread::sleep_for(300ms);  // let discovery traffic settle before timing
      const auto period = std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / rate_hz));
      auto next_t = std::chrono::steady_clock::now();
      msg::PoseStamped p;
      p.header.frame_id = "world";
      for (int i = 0; i < count; ++i) {
        p.x_m = i;
        p.header.stamp_ns = now_ns();
        pub->publish(p);
        next_t += period;
        std::this_thread::sleep_until(next_t);
      }
      std::this_thread::sleep_for(300ms);
      if (!run_sub) return 0;
    }
    std::vector<double> v;
    {
      std::lock_guard lock(mutex);
      v = lat_us;
    }
    if (v.empty()) {
      std::fprintf(stderr, "nothing received\n");
      return 1;
    }
    std::sort(v.begin(), v.end());
    auto q = [&](double f) {
      return v[std::min(v.size() - 1, static_cast<std::size_t>(f * static_cast<double>(v.size())))];
    };
    std::printf(
        "%s -> %s %s %.0f Hz: received %zu/%d  one-way us: median %.1f  p90 %.1f  p99 %.1f  max "
        "%.1f\n",
        transport::to_string(pub_vendor), transport::to_string(sub_vendor),
        best_effort ? "best-effort" : "reliable", rate_hz, v.size(), count, q(0.5), q(0.9), q(0.99),
        v.back());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dvpf_transport_bench: %s\n", e.what());
    return 1;
  }
}
