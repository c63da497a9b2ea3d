// `--demos BAG_DIR[:POSE_TOPIC[,COMMAND_TOPIC]]`: a bag written with dvpf_bag's BagWriter
// (poses and commands of a known circle, received slightly out of stamp order) read through
// learner::load_demonstration, the loader of dvpf_learn's subcommands and of the learner
// service, equals bit for bit the demonstration read from the CSV that the `dvpf_bag export
// --csv` executable writes of the same bag; the CLI learns the same model from both; and the
// errors (no pose topic, no command, a folder that is not a bag) name the bag and the topic.
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "dvpf/bag/bag_writer.hpp"
#include "dvpf/bag/error.hpp"
#include "dvpf/core/angle.hpp"
#include "dvpf/io/atomic_file.hpp"
#include "dvpf/io/io_error.hpp"
#include "dvpf/learner/demo_source.hpp"
#include "dvpf/learner/learner_service.hpp"
#include "dvpf/msg/cdr.hpp"
#include "dvpf/transport/inprocess.hpp"
#include "test_util.hpp"

namespace dvpf::learner {
namespace {

namespace fs = std::filesystem;

using dvpf::core::kPi;
constexpr std::int64_t kT0 = 1'765'800'000'000'000'000;
constexpr const char* kPose = "dvpf/vehicle/pose";
constexpr const char* kCmd = "dvpf/vehicle/cmd_vel";

bag::TopicInfo pose_topic(const std::string& name = kPose) {
  return {name, "dvpf_msgs/msg/PoseStamped", "cdr", {transport::Qos::sensor(5)}};
}
bag::TopicInfo cmd_topic() { return {kCmd, "dvpf_msgs/msg/VelocityCommand", "cdr", {}}; }

class BagDemosTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("dvpf_learner_bag_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  // A 1.5 m circle at 0.8 m, 0.8 rad/s, yaw tangent (wrapped: it crosses +-pi), poses at
  // 100 Hz for `seconds`; commands (the circle's velocity) at 20 Hz, stamped 3 ms after a
  // pose; receive times 1-4 ms after the stamps, so a command is sometimes received before
  // the pose stamped just before it. `commands` false: the command topic is declared, empty.
  fs::path write_circle_bag(const std::string& name, double seconds, bool commands = true,
                            bool poses = true) {
    const fs::path bag_dir = dir_ / name;
    bag::BagWriter w(bag_dir);
    if (poses) w.add_topic(pose_topic());
    w.add_topic(cmd_topic());
    const int n = static_cast<int>(seconds * 100.0);
    for (int k = 0; k <= n; ++k) {
      const std::int64_t stamp = kT0 + std::int64_t{k} * 10'000'000;
      const double t = 0.01 * k, phi = 0.8 * t;
      msg::PoseStamped p;
      p.header.stamp_ns = stamp;
      p.x_m = 1.5 * std::cos(phi);
      p.y_m = 1.5 * std::sin(phi);
      p.z_m = 0.8 + 0.001 * std::sin(7.0 * t);
      p.yaw_rad = std::remainder(phi + kPi / 2.0, 2.0 * kPi);
      if (poses) w.write(kPose, stamp + 4'000'000, msg::cdr::encode(p));
      if (commands && k % 5 == 0) {
        msg::VelocityCommand c;
        c.header.stamp_ns = stamp + 3'000'000;
        c.vx_mps = -1.2 * std::sin(phi);
        c.vy_mps = 1.2 * std::cos(phi);
        c.vz_mps = 0.01 * (k % 3);
        c.yaw_rate_radps = 0.8;
        w.write(kCmd, c.header.stamp_ns + 1'000'000, msg::cdr::encode(c));
      }
    }
    w.close();
    return bag_dir;
  }
  int run(const std::string& cmd) {
    const std::string full =
        cmd + " > " + (dir_ / "stdout.txt").string() + " 2> " + (dir_ / "stderr.txt").string();
    const int status = std::system(full.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  std::string file(const std::string& name) { return io::read_file(dir_ / name); }
  // The message of the error load_demonstration throws for `spec` ("" when none).
  static std::string load_error(const std::string& spec) {
    try {
      load_demonstration(spec, {});
    } catch (const std::exception& e) {
      return e.what();
    }
    return "";
  }
  fs::path dir_;
};

void expect_identical(const core::Demonstration& a, const core::Demonstration& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.dt_s, b.dt_s);
  EXPECT_EQ(a.commanded, b.commanded);
  ASSERT_EQ(a.state.size(), b.state.size());
  ASSERT_EQ(a.action.size(), b.action.size());
  std::size_t state_diff = 0, action_diff = 0;
  for (std::size_t i = 0; i < a.state.size(); ++i) state_diff += a.state[i] != b.state[i];
  for (std::size_t i = 0; i < a.action.size(); ++i) action_diff += a.action[i] != b.action[i];
  EXPECT_EQ(state_diff, 0U) << "states that differ in a bit";
  EXPECT_EQ(action_diff, 0U) << "actions that differ in a bit";
}

// Tests that a bag read straight by the learner's loader equals, bit for bit, the
// demonstration read from `dvpf_bag export --csv` of it (zero-order hold and step average),
// and that its actions are the recorded commands.
TEST_F(BagDemosTest, BagEqualsItsExportedCsv) {
  const fs::path bag_dir = write_circle_bag("circle", 8.0);
  const fs::path csv = dir_ / "circle.csv";  // named as the bag: the demonstrations' names too
  ASSERT_EQ(
      run(std::string(DVPF_BAG_EXE) + " export " + bag_dir.string() + " --csv -o " + csv.string()),
      0)
      << file("stderr.txt");
  for (const io::CommandSampling sampling :
       {io::CommandSampling::kZeroOrderHold, io::CommandSampling::kStepAverage}) {
    SCOPED_TRACE(sampling == io::CommandSampling::kZeroOrderHold ? "zero-order hold" : "average");
    const core::Demonstration from_bag = load_demonstration(bag_dir.string(), {0.0625, sampling});
    const core::Demonstration from_csv = load_demonstration(csv.string(), {0.0625, sampling});
    expect_identical(from_bag, from_csv);
    EXPECT_EQ(from_bag.name, "circle");
    EXPECT_EQ(from_bag.steps(), 128U);  // 8 s of 62.5 ms
    EXPECT_TRUE(from_bag.commanded);
  }
  // The explicit default topics read the same; the trailing '/' of a folder is no name.
  expect_identical(load_demonstration(bag_dir.string() + "/:" + kPose + "," + kCmd, {}),
                   load_demonstration(csv.string(), {}));
  // Zero-order hold: step k's action is the command of the pose at or before the step's
  // start, i.e. the command stamped last at or before that pose (stamps 50 j + 3 ms).
  const core::Demonstration d = load_demonstration(bag_dir.string(), {});
  for (std::size_t k = 0; k < d.steps(); ++k) {
    const std::int64_t pose_ns =
        (62'500'000 * static_cast<std::int64_t>(k)) / 10'000'000 * 10'000'000;
    if (pose_ns < 3'000'000) {
      EXPECT_EQ(d.action[k][0], 0.0) << k;  // before the first command
      continue;
    }
    const std::int64_t j = (pose_ns - 3'000'000) / 50'000'000;
    const double phi = 0.8 * (0.01 * static_cast<double>(5 * j));  // as written
    EXPECT_EQ(d.action[k][0], -1.2 * std::sin(phi)) << k;
    EXPECT_EQ(d.action[k][1], 1.2 * std::cos(phi)) << k;
    EXPECT_EQ(d.action[k][3], 0.8) << k;
  }
  // Yaw is unwrapped across +-pi (the circle turns 6.4 rad in 8 s).
  EXPECT_GT(d.state.back()[3] - d.state.front()[3], 6.0);
}

// Tests `BAG:POSE,` (no command topic): the executed velocities are the actions, as for a CSV
// without commanded columns.
TEST_F(BagDemosTest, EmptyCommandTopicGivesExecutedVelocities) {
  const fs::path bag_dir = write_circle_bag("circle", 2.0);
  const core::Demonstration d = load_demonstration(bag_dir.string() + ":" + kPose + ",", {});
  EXPECT_FALSE(d.commanded);
  ASSERT_GT(d.steps(), 0U);
  EXPECT_LT((d.action[5] - d.executed_velocity(5)).norm(), 1e-12);
}

// Tests the errors: each names the bag (or the argument) and the topic or the problem.
TEST_F(BagDemosTest, ErrorsNameTheBagAndTheTopic) {
  const fs::path no_cmd = write_circle_bag("no_cmd", 1.0, /*commands=*/false);
  std::string e = load_error(no_cmd.string());
  EXPECT_NE(e.find(no_cmd.string() + ": no commands on 'dvpf/vehicle/cmd_vel'"), std::string::npos)
      << e;
  EXPECT_NE(e.find("actions would all be zero"), std::string::npos) << e;

  const fs::path no_pose = write_circle_bag("no_pose", 1.0, true, /*poses=*/false);
  e = load_error(no_pose.string());
  EXPECT_NE(e.find(no_pose.string() + ": no topic 'dvpf/vehicle/pose' in the bag"),
            std::string::npos)
      << e;
  const fs::path circle = write_circle_bag("circle", 1.0);
  e = load_error(circle.string() + ":dvpf/mocap/pose");
  EXPECT_NE(e.find(circle.string() + ": no topic 'dvpf/mocap/pose' in the bag"), std::string::npos)
      << e;
  e = load_error(circle.string() + ":" + kPose + ",dvpf/other/cmd_vel");
  EXPECT_NE(e.find("no topic 'dvpf/other/cmd_vel'"), std::string::npos) << e;
  e = load_error(circle.string() + ":" + kCmd);  // a topic of another type
  EXPECT_NE(e.find("topic 'dvpf/vehicle/cmd_vel' has type 'dvpf_msgs/msg/VelocityCommand', "
                   "expected 'dvpf_msgs/msg/PoseStamped'"),
            std::string::npos)
      << e;
  e = load_error(circle.string() + ":,dvpf/vehicle/cmd_vel");
  EXPECT_NE(e.find("empty pose topic"), std::string::npos) << e;

  fs::create_directories(dir_ / "not_a_bag");
  e = load_error((dir_ / "not_a_bag").string());
  EXPECT_NE(e.find((dir_ / "not_a_bag").string()), std::string::npos) << e;
  EXPECT_NE(e.find("without metadata.yaml"), std::string::npos) << e;
  std::ofstream(dir_ / "a.csv") << "t,x,y,z,yaw\n0,0,0,0,0\n1,1,0,0,0\n";
  e = load_error((dir_ / "a.csv").string() + "x:dvpf/vehicle/pose");
  EXPECT_NE(e.find("is not a bag folder"), std::string::npos) << e;
  // A CSV path is still a CSV, and a missing one is named by the CSV reader.
  EXPECT_EQ(load_demonstration((dir_ / "a.csv").string(), {}).steps(), 16U);
  e = load_error((dir_ / "missing.csv").string());
  EXPECT_NE(e.find("missing.csv"), std::string::npos) << e;
  EXPECT_FALSE(demo_source_exists((dir_ / "missing.csv").string()));
  EXPECT_TRUE(demo_source_exists(circle.string()));
}

// Tests that `dvpf_learn transition --demos BAG` learns the model it learns from the bag's
// exported CSV (the same bytes), and that its error names the bag.
TEST_F(BagDemosTest, LearnTransitionFromABag) {
  const fs::path bag_dir = write_circle_bag("circle", 8.0);
  const fs::path csv = dir_ / "csv" / "circle.csv";
  fs::create_directories(csv.parent_path());
  ASSERT_EQ(
      run(std::string(DVPF_BAG_EXE) + " export " + bag_dir.string() + " --csv -o " + csv.string()),
      0)
      << file("stderr.txt");
  testing::write_small_config(dir_ / "small.yaml", 2);
  const std::string common =
      " --params " + (dir_ / "small.yaml").string() + " --seed 3 --log-level info";
  ASSERT_EQ(
      run(std::string(DVPF_LEARN_EXE) + " transition --demos " + bag_dir.string() + " --out " +
          (dir_ / "bag.dvpf").string() + " --json " + (dir_ / "bag.json").string() + common),
      0)
      << file("stderr.txt");
  EXPECT_NE(file("stderr.txt").find("loaded " + bag_dir.string() + ": 128 steps"),
            std::string::npos)
      << file("stderr.txt");
  ASSERT_EQ(run(std::string(DVPF_LEARN_EXE) + " transition --demos " + csv.string() + " --out " +
                (dir_ / "csv.dvpf").string() + " --json " + (dir_ / "csv.json").string() + common),
            0)
      << file("stderr.txt");
  EXPECT_EQ(file("bag.dvpf"), file("csv.dvpf"));
  const fs::path no_cmd = write_circle_bag("no_cmd", 1.0, false);
  EXPECT_EQ(run(std::string(DVPF_LEARN_EXE) + " transition --demos " + no_cmd.string() + " --out " +
                (dir_ / "x.dvpf").string() + " --json " + (dir_ / "x.json").string()),
            1);
  EXPECT_NE(file("stderr.txt").find(no_cmd.string() + ": no commands on 'dvpf/vehicle/cmd_vel'"),
            std::string::npos)
      << file("stderr.txt");
}

// Tests the learner service (in-process transport): a request naming a bag folder (a path on
// the service's host) learns what a request naming the bag's exported CSV learns (the same
// metrics), and a bag without commands fails the job naming the bag and the topic.
TEST_F(BagDemosTest, ServiceLearnsTransitionFromABag) {
  const fs::path bag_dir = write_circle_bag("circle", 12.0);
  const fs::path csv = dir_ / "circle.csv";
  ASSERT_EQ(
      run(std::string(DVPF_BAG_EXE) + " export " + bag_dir.string() + " --csv -o " + csv.string()),
      0)
      << file("stderr.txt");
  testing::write_small_config(dir_ / "small.yaml", 2);
  LearnerServiceParams params =
      parse_learner_service_params("config: small.yaml\n", "t.yaml", dir_);
  params.output_dir = dir_ / "out";
  auto participant = transport::make_inprocess_participant(31);
  LearnerService service(params, *participant);
  std::uint64_t id = 0;
  const auto learn = [&](const fs::path& demo) {
    msg::LearnerRequest r;
    r.correlation = {"bag_demos_test", ++id};
    r.kind = static_cast<std::uint8_t>(msg::LearnerRequestKind::kLearnTransition);
    r.demonstration_files = {demo.string()};
    return service.handle(r);
  };
  const msg::LearnerReply b = learn(bag_dir);
  ASSERT_TRUE(b.success) << b.error_message;
  const msg::LearnerReply c = learn(csv);
  ASSERT_TRUE(c.success) << c.error_message;
  ASSERT_EQ(b.metrics.size(), c.metrics.size());
  std::size_t compared = 0;
  for (std::size_t i = 0; i < b.metrics.size(); ++i) {
    EXPECT_EQ(b.metrics[i].name, c.metrics[i].name);
    if (b.metrics[i].name == "model_version" || b.metrics[i].name == "seconds") continue;
    EXPECT_EQ(b.metrics[i].value, c.metrics[i].value) << b.metrics[i].name;
    compared += b.metrics[i].name == "table1_all" ? 1 : 0;
  }
  EXPECT_EQ(compared, 1U) << "no table1_all metric in the reply";
  const fs::path no_cmd = write_circle_bag("no_cmd", 1.0, false);
  const msg::LearnerReply e = learn(no_cmd);
  EXPECT_FALSE(e.success);
  EXPECT_NE(e.error_message.find(no_cmd.string() + ": no commands on 'dvpf/vehicle/cmd_vel'"),
            std::string::npos)
      << e.error_message;
}

}  // namespace
}  // namespace dvpf::learner
