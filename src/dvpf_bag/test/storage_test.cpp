// The bag format without DDS: BagWriter / BagReader round trips, type names and definitions,
// rosbag2's layout (checked by an independent Python reader: sqlite3 + yaml), splitting by
// size and duration, crash safety (a killed writer loses only its open transaction; reindex
// makes the bag whole), and the errors for corrupt, truncated, wrong-version bags and
// read-only folders.
#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <regex>
#include <sstream>
#include <string>

#include "dvpf/bag/bag_reader.hpp"
#include "dvpf/bag/bag_writer.hpp"
#include "dvpf/bag/error.hpp"
#include "dvpf/bag/export_csv.hpp"
#include "dvpf/bag/metadata.hpp"
#include "dvpf/bag/type_registry.hpp"
#include "dvpf/io/demonstration_csv.hpp"
#include "dvpf/msg/cdr.hpp"
#include "dvpf/testing/messages.hpp"
#include "dvpf/testing/temp_dir.hpp"

namespace dvpf::bag {
namespace {

namespace fs = std::filesystem;
using transport::Qos;

class StorageTest : public ::testing::Test {
 protected:
  // A test may leave the folder read-only: give it back before tmp_ removes it.
  void TearDown() override {
    std::error_code ec;
    fs::permissions(root_, fs::perms::owner_all, ec);
  }
  static TopicInfo pose_topic() {
    return {"dvpf/vehicle/pose", "dvpf_msgs/msg/PoseStamped", "cdr", {Qos::sensor(5)}};
  }
  static TopicInfo model_topic() {
    return {
        "dvpf/model/transition", "dvpf_msgs/msg/TransitionModel", "cdr", {Qos::latched_model()}};
  }
  // Writes `n` poses 10 ms apart from t0 (+ one model) and returns the pose bytes.
  std::vector<std::vector<std::uint8_t>> write_poses(BagWriter& w, int n, std::int64_t t0) {
    w.add_topic(pose_topic());
    w.add_topic(model_topic());
    w.write("dvpf/model/transition", t0,
            msg::cdr::encode(msg::testing::random_message<msg::TransitionModel>(3, 4)));
    std::vector<std::vector<std::uint8_t>> sent;
    for (int i = 0; i < n; ++i) {
      sent.push_back(msg::cdr::encode(
          msg::testing::random_message<msg::PoseStamped>(static_cast<std::uint64_t>(i) + 1)));
      w.write("dvpf/vehicle/pose", t0 + (std::int64_t{i} + 1) * 10'000'000, sent.back());
    }
    return sent;
  }
  dvpf::testing::TempDir tmp_{"dvpf_bag_storage"};
  const fs::path root_ = tmp_.path();
};

constexpr std::int64_t kT0 = 1'765'800'000'000'000'000;

// Tests that SHA-256 gives the FIPS 180-2 test vectors.
TEST(TypeRegistryTest, Sha256KnownVectors) {
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
}

// Tests that DDS and ROS style type names map both ways.
TEST(TypeRegistryTest, TypeNamesMapBothWays) {
  EXPECT_EQ(ros_type_name("dvpf_msgs::PoseStamped"), "dvpf_msgs/msg/PoseStamped");
  EXPECT_EQ(dds_type_name("dvpf_msgs/msg/PoseStamped"), "dvpf_msgs::PoseStamped");
  EXPECT_EQ(ros_type_name("std_msgs::msg::dds_::String_"), "std_msgs/msg/String");
  EXPECT_EQ(ros_type_name("a::b::C"), "a/b/C");
  EXPECT_EQ(ros_type_name("Plain"), "Plain");
  EXPECT_EQ(dds_type_name("a/b/C"), "a::b::C");
}

// Tests that every DVPF topic type has a definition with its nested structs' IDL and a hash,
// and that the DDS name is recoverable from the text.
TEST(TypeRegistryTest, EveryTypeHasItsIdlAndHash) {
  std::set<std::string> hashes;
#define DVPF_CHECK_DEF(T)                                                            \
  {                                                                                  \
    const auto d = definition_of(msg::MsgTraits<msg::T>::name);                      \
    ASSERT_TRUE(d.has_value()) << #T;                                                \
    EXPECT_EQ(d->ros_name, "dvpf_msgs/msg/" #T);                                     \
    EXPECT_EQ(d->encoding, "ros2idl");                                               \
    EXPECT_NE(d->text.find("IDL: dvpf_msgs/msg/" #T "\n"), std::string::npos) << #T; \
    EXPECT_NE(d->text.find("struct " #T " {"), std::string::npos) << d->text;        \
    EXPECT_EQ(dds_name_in_definition(d->text).value_or(""), "dvpf_msgs::" #T);       \
    EXPECT_TRUE(std::regex_match(d->hash, std::regex("DVPF01_[0-9a-f]{64}"))) << #T; \
    hashes.insert(d->hash);                                                          \
    EXPECT_EQ(definition_of("dvpf_msgs/msg/" #T)->hash, d->hash);                    \
  }
  DVPF_MSG_TOPIC_TYPES(DVPF_CHECK_DEF)
#undef DVPF_CHECK_DEF
  EXPECT_EQ(hashes.size(), msg::kTopicTypeCount);  // one distinct hash per type
  const auto pose = definition_of("dvpf_msgs::PoseStamped");
  EXPECT_NE(pose->text.find("IDL: dvpf_msgs/msg/Header\n"), std::string::npos);
  EXPECT_NE(pose->text.find("double x_m;"), std::string::npos);
  EXPECT_NE(pose->text.find("// position of B's origin in W, metres"), std::string::npos);
  EXPECT_FALSE(definition_of("dvpf_msgs::NoSuchType").has_value());
  EXPECT_FALSE(definition_of("std_msgs/msg/String").has_value());
}

// Tests that QoS profiles survive the rosbag2 offered_qos_profiles string.
TEST(MetadataTest, QosProfilesRoundTrip) {
  Qos cmd = Qos::command(std::chrono::milliseconds(200));
  cmd.depth = -1;
  Qos latched = Qos::latched_model();
  latched.depth = -1;
  Qos sensor = Qos::sensor(5);
  sensor.depth = -1;
  const std::string text = qos_profiles_to_yaml({cmd, latched, sensor});
  EXPECT_NE(text.find("history: 3"), std::string::npos) << text;
  EXPECT_NE(text.find("avoid_ros_namespace_conventions: false"), std::string::npos);
  const auto back = qos_profiles_from_yaml(text, "test");
  ASSERT_EQ(back.size(), 3U);
  EXPECT_EQ(back[0], cmd);
  EXPECT_EQ(back[1], latched);
  EXPECT_EQ(back[2], sensor);
}

// Tests that a bag's custom_data (who recorded it) is written to metadata.yaml, read back in
// order (quotes and colons in values included) and shown by info; a bag without any writes no
// custom_data key (rosbag2 Humble's layout unchanged).
TEST_F(StorageTest, CustomDataRecordsWhoRecordedTheBag) {
  WriterOptions o;
  o.custom_data = {{"dvpf.recorded_by", "dvpf_bag 0.1.0"},
                   {"dvpf.host", "drone-1"},
                   {"dvpf.command_line", "dvpf_bag record -o 'a b' --all: \"x\""}};
  {
    BagWriter w(root_ / "bag", o);
    write_poses(w, 3, kT0);
  }
  BagReader r(root_ / "bag");
  EXPECT_EQ(r.metadata().custom_data, o.custom_data);
  EXPECT_EQ(read_metadata(root_ / "bag").custom_data, o.custom_data);
  const std::string info = info_text(r);
  EXPECT_NE(info.find("Custom data:       dvpf.recorded_by: dvpf_bag 0.1.0"), std::string::npos)
      << info;
  {
    BagWriter w(root_ / "plain");
    write_poses(w, 1, kT0);
  }
  EXPECT_EQ(metadata_to_yaml(read_metadata(root_ / "plain")).find("custom_data"),
            std::string::npos);
  EXPECT_TRUE(read_metadata(root_ / "plain").custom_data.empty());
}

// Tests that messages come back in timestamp order with their bytes, with the topics, QoS,
// definitions and counts.
TEST_F(StorageTest, WrittenMessagesReadBackInOrderWithTheirBytes) {
  std::vector<std::vector<std::uint8_t>> sent;
  {
    BagWriter w(root_ / "bag");
    sent = write_poses(w, 50, kT0);
  }
  BagReader r(root_ / "bag");
  EXPECT_EQ(r.metadata().message_count, 51U);
  EXPECT_EQ(r.metadata().starting_time_ns, kT0);
  EXPECT_EQ(r.metadata().duration_ns, 500'000'000);
  ASSERT_EQ(r.topics().size(), 2U);
  EXPECT_TRUE(r.topics().at("dvpf/model/transition").latched());
  EXPECT_FALSE(r.topics().at("dvpf/vehicle/pose").reliable());
  ASSERT_TRUE(r.definitions().count("dvpf_msgs/msg/PoseStamped"));
  EXPECT_EQ(r.definitions().at("dvpf_msgs/msg/PoseStamped").hash,
            definition_of("dvpf_msgs::PoseStamped")->hash);
  BagMessage m;
  ASSERT_TRUE(r.next(m));
  EXPECT_EQ(m.topic, "dvpf/model/transition");
  for (std::size_t i = 0; i < sent.size(); ++i) {
    ASSERT_TRUE(r.next(m));
    EXPECT_EQ(m.topic, "dvpf/vehicle/pose");
    EXPECT_EQ(m.timestamp_ns, kT0 + static_cast<std::int64_t>(i + 1) * 10'000'000);
    EXPECT_EQ(m.data, sent[i]);
  }
  EXPECT_FALSE(r.next(m));
  r.set_topics({"dvpf/vehicle/pose"});
  r.seek(kT0 + 250'000'000);
  ASSERT_TRUE(r.next(m));
  EXPECT_EQ(m.data, sent[24]);
  EXPECT_EQ(r.corrupt_rows(), 0U);
}

// Tests that info lists files, duration, counts and one line per topic as ros2 bag info does.
TEST_F(StorageTest, InfoShowsDurationCountsAndTopics) {
  {
    BagWriter w(root_ / "flight");
    write_poses(w, 10, kT0);
  }
  BagReader r(root_ / "flight");
  const std::string info = info_text(r);
  EXPECT_NE(info.find("Files:             flight_0.db3\n"), std::string::npos) << info;
  EXPECT_NE(info.find("Storage id:        sqlite3\n"), std::string::npos) << info;
  EXPECT_NE(info.find("Duration:          0.100s\n"), std::string::npos) << info;
  EXPECT_NE(info.find("Messages:          11\n"), std::string::npos) << info;
  EXPECT_NE(info.find("Topic: dvpf/vehicle/pose | Type: dvpf_msgs/msg/PoseStamped | Count: 10 | "
                      "Serialization Format: cdr\n"),
            std::string::npos)
      << info;
  EXPECT_NE(info.find("Topic: dvpf/model/transition | Type: dvpf_msgs/msg/TransitionModel | "
                      "Count: 1 | Serialization Format: cdr | latched\n"),
            std::string::npos)
      << info;
  EXPECT_TRUE(std::regex_search(
      info, std::regex(R"(Start: +\w+ +\d+ \d{4} [\d:]+\.\d{3} \(1765800000\.000000000\))")))
      << info;
  EXPECT_TRUE(std::regex_search(info, std::regex(R"(Bag size: +[\d.]+ KiB)"))) << info;
}

int run_python_check(const fs::path& bag, std::string* out) {
  const std::string cmd = std::string(DVPF_PYTHON) + " " + DVPF_CHECK_SCRIPT + " " + bag.string() +
                          " > " + (bag.parent_path() / "check.log").string() + " 2>&1";
  const int rc = std::system(cmd.c_str());
  std::ifstream in(bag.parent_path() / "check.log");
  std::stringstream s;
  s << in.rdbuf();
  *out = s.str();
  return rc;
}

// Tests that split files (by size) hold every message, in order, and that an independent
// reader (Python sqlite3 + yaml, following rosbag2's schema) accepts the layout.
TEST_F(StorageTest, SplitBySizeKeepsEveryMessageAndTheLayoutIsRosbag2s) {
  WriterOptions o;
  o.max_bag_size_bytes = 200'000;
  o.max_transaction_ns = 0;  // commit after every message: splits as soon as the size is reached
  std::vector<std::vector<std::uint8_t>> sent;
  {
    BagWriter w(root_ / "split", o);
    w.add_topic(pose_topic());
    w.add_topic({"dvpf/camera/cloud", "dvpf_msgs/msg/PointCloud", "cdr", {Qos::sensor(2)}});
    for (int i = 0; i < 300; ++i) {
      auto cloud = msg::testing::random_message<msg::PointCloud>(static_cast<std::uint64_t>(i), 1);
      cloud.xyz_m.assign(600, 0.5F);  // ~2.4 kB
      sent.push_back(msg::cdr::encode(cloud));
      w.write("dvpf/camera/cloud", kT0 + std::int64_t{i} * 1'000'000, sent.back());
      w.write("dvpf/vehicle/pose", kT0 + std::int64_t{i} * 1'000'000 + 1,
              msg::cdr::encode(msg::testing::random_message<msg::PoseStamped>(7)));
    }
  }
  BagReader r(root_ / "split");
  EXPECT_GE(r.files().size(), 3U);
  EXPECT_EQ(r.metadata().files.size(), r.files().size());
  std::uint64_t sum = 0;
  for (const auto& f : r.metadata().files) {
    sum += f.message_count;
    EXPECT_LE(fs::file_size(root_ / "split" / f.path), 200'000U + 64'000U) << f.path;
  }
  EXPECT_EQ(sum, 600U);
  r.set_topics({"dvpf/camera/cloud"});
  BagMessage m;
  std::size_t i = 0;
  std::int64_t last = 0;
  while (r.next(m)) {
    ASSERT_LT(i, sent.size());
    EXPECT_EQ(m.data, sent[i]) << i;
    EXPECT_GE(m.timestamp_ns, last);
    last = m.timestamp_ns;
    ++i;
  }
  EXPECT_EQ(i, 300U);
  std::string log;
  EXPECT_EQ(run_python_check(root_ / "split", &log), 0) << log;
  EXPECT_NE(log.find("OK"), std::string::npos) << log;
}

// Tests that a bag is split when its messages span the maximum duration.
TEST_F(StorageTest, SplitByDuration) {
  WriterOptions o;
  o.max_bag_duration_ns = 1'000'000'000;
  {
    BagWriter w(root_ / "dur", o);
    w.add_topic(pose_topic());
    for (int i = 0; i < 350; ++i) {  // 3.5 s at 100 Hz
      w.write("dvpf/vehicle/pose", kT0 + std::int64_t{i} * 10'000'000,
              msg::cdr::encode(msg::testing::random_message<msg::PoseStamped>(1)));
    }
  }
  BagReader r(root_ / "dur");
  ASSERT_EQ(r.metadata().files.size(), 4U);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(r.metadata().files[k].message_count, 100U);
  EXPECT_EQ(r.metadata().files[3].message_count, 50U);
  EXPECT_EQ(r.metadata().files[1].starting_time_ns, kT0 + 1'000'000'000);
  EXPECT_EQ(r.count_messages().at("dvpf/vehicle/pose"), 350U);
}

// Tests that reindex rebuilds a deleted metadata.yaml with the same topics and counts, and that
// a bag without one names the fix.
// Tests that a bag whose timestamps span more than int64 (near INT64_MIN and near now: found by
// the bag fuzz target, where reindex overflowed) is indexed, listed and read with the duration
// saturated, not undefined behaviour.
TEST_F(StorageTest, ExtremeTimestampsDoNotOverflow) {
  {
    BagWriter w(root_ / "x");
    write_poses(w, 5, kT0);
    w.close();
  }
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open((root_ / "x" / "x_0.db3").c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, "UPDATE messages SET timestamp = -9201672951320180928 WHERE id = 1",
                         nullptr, nullptr, nullptr),
            SQLITE_OK);
  sqlite3_close(db);
  const BagMetadata m = reindex(root_ / "x");
  EXPECT_EQ(m.starting_time_ns, -9201672951320180928LL);
  EXPECT_EQ(m.duration_ns, std::numeric_limits<std::int64_t>::max());
  BagReader r(root_ / "x");
  EXPECT_NE(info_text(r).find("Messages:          6"), std::string::npos) << info_text(r);
  BagMessage msg;
  std::size_t n = 0;
  while (r.next(msg)) ++n;
  EXPECT_EQ(n, 6U);
}

TEST_F(StorageTest, ReindexRebuildsMetadata) {
  WriterOptions o;
  o.max_bag_duration_ns = 200'000'000;
  BagMetadata before;
  {
    BagWriter w(root_ / "re", o);
    write_poses(w, 60, kT0);
    w.close();
    before = w.metadata();
  }
  fs::remove(root_ / "re" / kMetadataFile);
  try {
    BagReader r(root_ / "re");
    FAIL() << "opened a bag without metadata.yaml";
  } catch (const BagError& e) {
    EXPECT_TRUE(std::regex_search(e.what(), std::regex("metadata.yaml: missing.*dvpf_bag reindex")))
        << e.what();
  }
  const BagMetadata after = reindex(root_ / "re");
  EXPECT_EQ(after.message_count, before.message_count);
  EXPECT_EQ(after.starting_time_ns, before.starting_time_ns);
  EXPECT_EQ(after.duration_ns, before.duration_ns);
  EXPECT_EQ(after.relative_file_paths, before.relative_file_paths);
  ASSERT_EQ(after.topics_with_message_count.size(), 2U);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(after.topics_with_message_count[i].topic, before.topics_with_message_count[i].topic);
    EXPECT_EQ(after.topics_with_message_count[i].message_count,
              before.topics_with_message_count[i].message_count);
  }
  BagReader r(root_ / "re");
  EXPECT_EQ(r.metadata().message_count, 61U);
}

// Tests that a writer killed (SIGKILL) in the middle of a transaction leaves a bag that opens,
// holds every committed message and, after reindex, counts them.
TEST_F(StorageTest, KilledWriterLosesOnlyItsOpenTransaction) {
  const fs::path dir = root_ / "killed";
  const pid_t pid = fork();
  if (pid == 0) {
    WriterOptions o;
    o.max_transaction_ns = std::int64_t{1} << 62;  // only explicit commits
    BagWriter w(dir, o);
    w.add_topic(pose_topic());
    const auto bytes = msg::cdr::encode(msg::testing::random_message<msg::PoseStamped>(5));
    for (int i = 0; i < 1000; ++i) {
      w.write("dvpf/vehicle/pose", kT0 + i, bytes);
      if (i == 799) w.commit();
    }
    ::raise(SIGKILL);  // 200 messages in the open transaction
  }
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status));
  {
    BagReader r(dir);  // metadata.yaml from the start: the bag opens
    EXPECT_EQ(r.count_messages().at("dvpf/vehicle/pose"), 800U);
  }
  const BagMetadata m = reindex(dir);
  EXPECT_EQ(m.message_count, 800U);
  EXPECT_EQ(m.duration_ns, 799);
  BagReader r(dir);
  EXPECT_EQ(r.metadata().message_count, 800U);
}

// Tests that a file that is not a database is an error naming it.
TEST_F(StorageTest, GarbageFileIsAnErrorNamingIt) {
  {
    BagWriter w(root_ / "g");
    write_poses(w, 5, kT0);
  }
  {
    std::ofstream f(root_ / "g" / "g_0.db3", std::ios::binary | std::ios::trunc);
    f << std::string(8192, 'x');
  }
  try {
    BagReader r(root_ / "g");
    FAIL() << "opened a garbage file";
  } catch (const BagError& e) {
    EXPECT_TRUE(std::regex_search(e.what(), std::regex("g_0\\.db3.*not an SQLite database")))
        << e.what();
  }
}

// Tests that a truncated file is an error naming it.
TEST_F(StorageTest, TruncatedFileIsAnErrorNamingIt) {
  {
    BagWriter w(root_ / "t");
    write_poses(w, 2000, kT0);
  }
  const fs::path f = root_ / "t" / "t_0.db3";
  fs::resize_file(f, fs::file_size(f) / 2);
  try {
    BagReader r(root_ / "t");
    FAIL() << "opened a truncated file";
  } catch (const BagError& e) {
    EXPECT_TRUE(std::regex_search(e.what(), std::regex("t_0\\.db3: truncated: \\d+ bytes")))
        << e.what();
  }
}

// Tests that an unsupported metadata or schema version is an error naming the file.
TEST_F(StorageTest, WrongVersionsAreErrorsNamingTheFile) {
  {
    BagWriter w(root_ / "v");
    write_poses(w, 3, kT0);
  }
  const fs::path meta = root_ / "v" / kMetadataFile;
  std::string text;
  {
    std::ifstream in(meta);
    std::stringstream s;
    s << in.rdbuf();
    text = s.str();
  }
  {
    std::ofstream out(meta, std::ios::trunc);
    out << std::regex_replace(text, std::regex("version: 5"), "version: 99");
  }
  try {
    BagReader r(root_ / "v");
    FAIL();
  } catch (const BagError& e) {
    EXPECT_TRUE(std::regex_search(
        e.what(), std::regex("metadata.yaml: metadata version 99 is not supported")))
        << e.what();
  }
  {
    std::ofstream out(meta, std::ios::trunc);
    out << text;
  }
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open((root_ / "v" / "v_0.db3").c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, "UPDATE schema SET schema_version = 99", nullptr, nullptr, nullptr),
            SQLITE_OK);
  sqlite3_close(db);
  try {
    BagReader r(root_ / "v");
    FAIL();
  } catch (const BagError& e) {
    EXPECT_TRUE(
        std::regex_search(e.what(), std::regex("v_0\\.db3: schema version 99 is not supported")))
        << e.what();
  }
}

// Tests that a read-only output folder (as an unprivileged user: root ignores modes, so the
// check runs in a child that drops to uid 65534) and a non-empty one are clear errors.
TEST_F(StorageTest, ReadOnlyOrNonEmptyFolderIsAClearError) {
  const fs::path ro = root_ / "ro";
  fs::create_directories(ro);
  fs::permissions(ro, fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read |
                          fs::perms::group_exec | fs::perms::others_read | fs::perms::others_exec);
  fs::permissions(root_, fs::perms::all);
  const pid_t pid = fork();
  if (pid == 0) {
    if (::geteuid() == 0 && (::setgid(65534) != 0 || ::setuid(65534) != 0)) _exit(3);
    try {
      BagWriter w(ro / "bag");
      _exit(1);
    } catch (const BagError& e) {
      const bool named = std::string(e.what()).find((ro / "bag").string()) != std::string::npos;
      _exit(named ? 0 : 2);
    }
  }
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "1: created a bag, 2: error without the folder, 3: setuid";
  fs::create_directories(root_ / "full");
  std::ofstream(root_ / "full" / "x") << "x";
  EXPECT_THROW(
      {
        try {
          BagWriter w(root_ / "full");
        } catch (const BagError& e) {
          EXPECT_NE(std::string(e.what()).find("already exists and is not an empty folder"),
                    std::string::npos);
          throw;
        }
      },
      BagError);
}

// Tests that export --csv writes one row per pose with the commanded velocity in effect, in
// the demonstration CSV that dvpf_io (the learner) parses.
TEST_F(StorageTest, ExportCsvHoldsPosesWithTheCommandInEffect) {
  {
    BagWriter w(root_ / "e");
    w.add_topic(pose_topic());
    w.add_topic({"dvpf/vehicle/cmd_vel", "dvpf_msgs/msg/VelocityCommand", "cdr", {}});
    for (int i = 0; i < 10; ++i) {
      msg::PoseStamped p;
      p.header.stamp_ns = kT0 + std::int64_t{i} * 100'000'000;
      p.x_m = 0.1 * i;
      p.yaw_rad = 0.5;
      w.write("dvpf/vehicle/pose", p.header.stamp_ns, msg::cdr::encode(p));
      if (i == 3) {
        msg::VelocityCommand c;
        c.header.stamp_ns = p.header.stamp_ns;
        c.vx_mps = 0.25;
        w.write("dvpf/vehicle/cmd_vel", c.header.stamp_ns + 1, msg::cdr::encode(c));
      }
    }
  }
  BagReader r(root_ / "e");
  CsvExportStats st;
  const std::string csv = export_demonstration_csv(r, {}, &st);
  EXPECT_EQ(st.rows, 10U);
  EXPECT_EQ(st.commands, 1U);
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "t_s,x,y,z,yaw,vx,vy,vz,yaw_rate");
  std::getline(in, line);
  EXPECT_EQ(line, "0.000000000,0,0,0,0.5,0,0,0,0");
  for (int i = 0; i < 3; ++i) std::getline(in, line);
  // Lossless: 0.1 * 3 is not 0.3 in binary, and the CSV says so.
  EXPECT_EQ(line, "0.300000000,0.30000000000000004,0,0,0.5,0.25,0,0,0");
  // The learner's reader takes it: commanded velocities as actions.
  const io::RawTrajectory traj = io::parse_demonstration_csv(csv, "export");
  ASSERT_EQ(traj.t_s.size(), 10U);
  EXPECT_TRUE(traj.has_command());
  EXPECT_DOUBLE_EQ(traj.command[3][0], 0.25);
  EXPECT_DOUBLE_EQ(traj.command[2][0], 0.0);
  CsvExportOptions bad;
  bad.pose_topic = "dvpf/vehicle/cmd_vel";
  EXPECT_THROW(export_demonstration_csv(r, bad), BagError);
  // Parsing the CSV gives bit for bit what the rows give directly (the learner's path).
  const io::RawTrajectory direct = to_raw_trajectory(read_demonstration_rows(r, {}), {});
  EXPECT_EQ(direct.t_s, traj.t_s);
  EXPECT_EQ(direct.commanded, traj.commanded);
  ASSERT_EQ(direct.state.size(), traj.state.size());
  for (std::size_t i = 0; i < traj.state.size(); ++i) {
    EXPECT_EQ(direct.state[i], traj.state[i]) << i;
    EXPECT_EQ(direct.command[i], traj.command[i]) << i;
  }
}

// Tests that a bag whose command topic holds no command is refused naming the bag and the
// topic (the actions would all be zero), that no command topic at all gives a CSV without
// command columns, and that a pose topic missing from the bag is named.
TEST_F(StorageTest, ExportRefusesABagWithoutCommands) {
  {
    BagWriter w(root_ / "nocmd");
    w.add_topic(pose_topic());
    w.add_topic({"dvpf/vehicle/cmd_vel", "dvpf_msgs/msg/VelocityCommand", "cdr", {}});
    for (int i = 0; i < 3; ++i) {
      msg::PoseStamped p;
      p.header.stamp_ns = kT0 + std::int64_t{i} * 100'000'000;
      w.write("dvpf/vehicle/pose", p.header.stamp_ns, msg::cdr::encode(p));
    }
  }
  BagReader r(root_ / "nocmd");
  try {
    export_demonstration_csv(r, {});
    FAIL() << "no error";
  } catch (const BagError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find((root_ / "nocmd").string()), std::string::npos) << what;
    EXPECT_NE(what.find("no commands on 'dvpf/vehicle/cmd_vel'"), std::string::npos) << what;
  }
  CsvExportOptions poses_only;
  poses_only.command_topic = "";
  const std::string csv = export_demonstration_csv(r, poses_only);
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "t_s,x,y,z,yaw");
  EXPECT_FALSE(io::parse_demonstration_csv(csv, "poses").has_command());
  CsvExportOptions other;
  other.pose_topic = "dvpf/other/pose";
  try {
    export_demonstration_csv(r, other);
    FAIL() << "no error";
  } catch (const BagError& e) {
    EXPECT_NE(std::string(e.what()).find("no topic 'dvpf/other/pose'"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace dvpf::bag
