// dvpf_bag_bench: sustained record rate of the bag recorder (a CLI, not a timed test).
//
//   dvpf_bag_bench --size 100 --rate 50000 --seconds 5      # small samples: messages/s, loss
//   dvpf_bag_bench --size 1000000 --rate 50 --seconds 5     # 1 MB samples: MB/s
//   dvpf_bag_bench --size 16000000 --rate 4 --seconds 5     # 16 MB samples
//   dvpf_bag_bench --storage-only --size 100 --count 500000 # BagWriter alone
//
// A child process publishes PointCloud samples of about --size bytes (raw, reliable,
// keep-last --writer-depth) at --rate on a leased DDS domain; this process records them with
// bag::Recorder and reports what arrived, the loss, the rate, MB/s and the recorder's CPU share
// (this process only: the publisher runs in the child).
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <thread>

#include "dvpf/bag/bag_writer.hpp"
#include "dvpf/bag/recorder.hpp"
#include "dvpf/io/args.hpp"
#include "dvpf/io/log.hpp"
#include "dvpf/io/stop_signal.hpp"
#include "dvpf/msg/cdr.hpp"
#include "dvpf/transport/domain_lease.hpp"
#include "dvpf/transport/factory.hpp"

namespace {

namespace tr = dvpf::transport;
namespace io = dvpf::io;
namespace bag = dvpf::bag;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr const char* kTopic = "dvpf/bench/data";

std::vector<std::uint8_t> sample_of_size(std::size_t size) {
  dvpf::msg::PointCloud c;
  c.header.frame_id = "bench";
  const std::size_t overhead = dvpf::msg::cdr::encode(c).size();
  c.rgb.assign(size > overhead ? size - overhead : 0, 0x5a);
  return dvpf::msg::cdr::encode(c);
}

double cpu_s() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec) * 1e-6;
}

int storage_only(std::size_t size, std::uint64_t count, const fs::path& dir) {
  const auto bytes = sample_of_size(size);
  const auto t0 = Clock::now();
  const double c0 = cpu_s();
  {
    bag::BagWriter w(dir);
    w.add_topic({kTopic, "dvpf_msgs/msg/PointCloud", "cdr", {tr::Qos::status(10)}});
    for (std::uint64_t i = 0; i < count && !io::stop_requested(); ++i) {
      w.write(kTopic, static_cast<std::int64_t>(i), bytes);
    }
  }
  const double s = std::chrono::duration<double>(Clock::now() - t0).count();
  std::printf(
      "storage only: %llu messages of %zu B in %.3f s: %.0f messages/s, %.1f MB/s, "
      "CPU %.0f%% of one core\n",
      static_cast<unsigned long long>(count), bytes.size(), s, static_cast<double>(count) / s,
      static_cast<double>(count * bytes.size()) / s / 1e6, 100.0 * (cpu_s() - c0) / s);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    double size_d = 100, rate = 1000, seconds = 5;
    std::uint64_t count = 200000;
    std::string writer_vendor = "cyclonedds", recorder_vendor = "cyclonedds", out;
    bool storage = false;
    int writer_depth = 1000, reader_depth = 1000;
    io::ArgParser p("dvpf_bag_bench", "Sustained record rate of dvpf_bag (see the file header).");
    p.option("--size", "BYTES", "serialized sample size (default 100)", &size_d);
    p.option("--rate", "HZ", "samples per second the publisher sends (default 1000)", &rate);
    p.option("--seconds", "S", "how long it publishes (default 5)", &seconds);
    p.option("--writer-dds", "VENDOR", "publisher's vendor (default cyclonedds)", &writer_vendor);
    p.option("--dds", "VENDOR", "recorder's vendor (default cyclonedds)", &recorder_vendor);
    p.option("--out", "DIR", "bag folder (default: a temporary one, removed)", &out);
    p.flag("--storage-only", "BagWriter alone, --count messages", &storage);
    p.option("--count", "N", "with --storage-only (default 200000)", &count);
    p.option("--writer-depth", "N", "publisher's keep-last depth (default 1000)", &writer_depth);
    p.option("--reader-depth", "N", "recorder's reader depth (default 1000)", &reader_depth);
    io::add_log_level_option(p);
    const std::vector<std::string> args(argv + 1, argv + argc);
    if (!p.parse(args)) {
      std::cout << p.help();
      return 0;
    }
    io::install_stop_handlers();
    const auto size = static_cast<std::size_t>(size_d);
    const fs::path dir =
        out.empty() ? fs::temp_directory_path() / ("dvpf_bag_bench_" + std::to_string(::getpid()))
                    : fs::path(out);
    fs::remove_all(dir);
    if (storage) {
      const int rc = storage_only(size, count, dir);
      if (out.empty()) fs::remove_all(dir);
      return rc;
    }
    const tr::DomainLease lease;
    const auto bytes = sample_of_size(size);
    const auto n = static_cast<std::uint64_t>(rate * seconds);
    int pipe_fd[2];
    if (pipe(pipe_fd) != 0) throw std::runtime_error("pipe failed");
    const pid_t child = fork();
    if (child == 0) {  // the publisher
      close(pipe_fd[0]);
      auto pp = tr::make_participant({tr::parse_vendor(writer_vendor), lease.id(), "bench_pub"});
      tr::Qos q = tr::Qos::status(writer_depth);
      auto w = pp->create_raw_writer(kTopic, "dvpf_msgs::PointCloud", q);
      const auto deadline = Clock::now() + std::chrono::seconds(30);
      while (w->matched() < 1 && Clock::now() < deadline) {
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(500));  // the recorder's reader settles
      std::uint64_t sent = 0;
      const auto period = std::chrono::duration<double>(1.0 / rate);
      const auto t0 = Clock::now();
      for (; sent < n; ++sent) {
        std::this_thread::sleep_until(  // the publishing rate
            t0 + std::chrono::duration_cast<Clock::duration>(period * static_cast<double>(sent)));
        w->write(bytes);
      }
      const double s = std::chrono::duration<double>(Clock::now() - t0).count();
      std::this_thread::sleep_for(std::chrono::seconds(2));  // reliable delivery finishes
      const double msg[2] = {static_cast<double>(sent), s};
      if (write(pipe_fd[1], msg, sizeof(msg)) != sizeof(msg)) _exit(1);
      _exit(0);
    }
    close(pipe_fd[1]);
    auto rp = tr::make_participant({tr::parse_vendor(recorder_vendor), lease.id(), "bench_rec"});
    bag::RecorderOptions ro;
    ro.topics = {kTopic};
    ro.reader_depth = reader_depth;
    bag::Recorder rec(*rp, dir, ro);
    double msg[2] = {0, 0};
    // Wait for the first sample, then measure the recorder's CPU from there.
    while (rec.stats().received == 0 && !io::stop_requested()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    const double c0 = cpu_s();
    const auto t0 = Clock::now();
    const ssize_t got = read(pipe_fd[0], msg, sizeof(msg));  // the child is done
    waitpid(child, nullptr, 0);
    const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
    const double cpu = cpu_s() - c0;
    rec.stop();
    const auto st = rec.stats();
    const auto sent = static_cast<std::uint64_t>(got == sizeof(msg) ? msg[0] : 0);
    const double pub_s = msg[1];
    std::printf(
        "%zu B samples, %s -> %s: sent %llu in %.2f s (%.0f/s), recorded %llu, lost %lld; "
        "%.0f messages/s, %.1f MB/s recorded; recorder CPU %.0f%% of one core\n",
        bytes.size(), writer_vendor.c_str(), recorder_vendor.c_str(),
        static_cast<unsigned long long>(sent), pub_s, static_cast<double>(sent) / pub_s,
        static_cast<unsigned long long>(st.written),
        static_cast<long long>(sent) - static_cast<long long>(st.written),
        static_cast<double>(st.written) / pub_s,
        static_cast<double>(st.written * bytes.size()) / pub_s / 1e6, 100.0 * cpu / wall);
    if (out.empty()) fs::remove_all(dir);
    return st.written == sent ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "dvpf_bag_bench: " << e.what() << "\n";
    return 1;
  }
}
