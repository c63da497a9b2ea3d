// libFuzzer target: the bag reader (what `dvpf_bag info | play | export | reindex` run on a bag
// someone else made). The first input byte chooses the part under attack, the rest is its bytes:
//   even: metadata.yaml text (metadata_from_yaml, then the offered-QoS strings of its topics);
//   odd : the database file DIR_0.db3, beside a valid metadata.yaml: BagReader opens it, lists
//         topics and definitions, counts, reads every message, info text, CSV export, reindex.
// Each either works or throws BagError naming the file; nothing else escapes, no memory error.
//
// DVPF_FUZZ_WRITE_SEEDS=DIR: writes a small valid bag's metadata and database (poses, commands,
// a latched model) to DIR as the two seeds, and exits.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "dvpf/bag/bag_reader.hpp"
#include "dvpf/bag/bag_writer.hpp"
#include "dvpf/bag/error.hpp"
#include "dvpf/bag/export_csv.hpp"
#include "dvpf/bag/metadata.hpp"
#include "dvpf/msg/cdr.hpp"
#include "dvpf/testing/messages.hpp"

namespace {

namespace fs = std::filesystem;
using namespace dvpf;

// A folder of this process, removed at exit.
struct Scratch {
  fs::path dir = fs::temp_directory_path() / ("dvpf_fuzz_bag_" + std::to_string(::getpid()));
  Scratch() {
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~Scratch() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
};

const fs::path& scratch() {
  static const Scratch s;
  return s.dir;
}

std::string slurp(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

void spit(const fs::path& f, const char* data, std::size_t size) {
  std::ofstream out(f, std::ios::binary | std::ios::trunc);
  out.write(data, static_cast<std::streamsize>(size));
}

// A small valid bag in scratch()/seed/bag (named as the bag under attack: metadata.yaml names
// its file bag_0.db3): 20 poses, 5 commands, one latched model.
const fs::path& seed_bag() {
  static const fs::path dir = [] {
    const fs::path d = scratch() / "seed" / "bag";
    fs::remove_all(d);
    fs::create_directories(d.parent_path());
    bag::BagWriter w(d);
    w.add_topic(
        {"dvpf/vehicle/pose", "dvpf_msgs/msg/PoseStamped", "cdr", {transport::Qos::sensor(5)}});
    w.add_topic({"dvpf/vehicle/cmd_vel",
                 "dvpf_msgs/msg/VelocityCommand",
                 "cdr",
                 {transport::Qos::command()}});
    w.add_topic({"dvpf/model/transition",
                 "dvpf_msgs/msg/TransitionModel",
                 "cdr",
                 {transport::Qos::latched_model()}});
    constexpr std::int64_t kT0 = 1'765'800'000'000'000'000;
    w.write("dvpf/model/transition", kT0,
            msg::cdr::encode(msg::testing::random_message<msg::TransitionModel>(3, 4)));
    for (std::uint64_t i = 0; i < 20; ++i) {
      auto p = msg::testing::random_message<msg::PoseStamped>(i + 1);
      p.header.stamp_ns = kT0 + static_cast<std::int64_t>(i) * 10'000'000;
      w.write("dvpf/vehicle/pose", p.header.stamp_ns, msg::cdr::encode(p));
      if (i % 4 == 0) {
        auto c = msg::testing::random_message<msg::VelocityCommand>(i + 100);
        c.header.stamp_ns = p.header.stamp_ns;
        w.write("dvpf/vehicle/cmd_vel", c.header.stamp_ns, msg::cdr::encode(c));
      }
    }
    w.close();
    return d;
  }();
  return dir;
}

void read_metadata_text(const std::string& text) {
  try {
    const bag::BagMetadata m = bag::metadata_from_yaml(text, "fuzz/metadata.yaml");
    (void)bag::metadata_to_yaml(m);
  } catch (const bag::BagError&) {
  }
  try {
    (void)bag::qos_profiles_from_yaml(text, "fuzz/offered_qos_profiles");
  } catch (const bag::BagError&) {
  }
}

void read_database(const char* data, std::size_t size) {
  const fs::path dir = scratch() / "bag";
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::copy_file(seed_bag() / "metadata.yaml", dir / "metadata.yaml");
  spit(dir / "bag_0.db3", data, size);
  try {
    bag::BagReader r(dir);
    (void)r.topics();
    (void)r.definitions();
    (void)r.count_messages();
    (void)bag::info_text(r);
    bag::BagMessage m;
    std::size_t n = 0;
    while (r.next(m) && n < 100000) ++n;
    r.seek(1'765'800'000'100'000'000);
    (void)r.next(m);
    r.seek(0);
    (void)bag::export_demonstration_csv(r, {});
    (void)bag::to_raw_trajectory(bag::read_demonstration_rows(r, {}), {});  // dvpf_learner's path
  } catch (const bag::BagError&) {
  }
  try {
    (void)bag::reindex(dir);
  } catch (const bag::BagError&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  if (const char* dir = std::getenv("DVPF_FUZZ_WRITE_SEEDS")) {
    fs::create_directories(dir);
    std::string meta(1, '\0');  // the first byte picks the part
    meta.append(slurp(seed_bag() / "metadata.yaml"));
    std::string db(1, '\1');
    db.append(slurp(seed_bag() / "bag_0.db3"));
    spit(fs::path(dir) / "metadata", meta.data(), meta.size());
    spit(fs::path(dir) / "database", db.data(), db.size());
    std::exit(0);
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const char* rest = reinterpret_cast<const char*>(data + 1);
  if (data[0] % 2 == 0) {
    read_metadata_text(std::string(rest, size - 1));
  } else {
    read_database(rest, size - 1);
  }
  return 0;
}
