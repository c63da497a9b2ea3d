#include "dvpf/planner/planner_node.hpp"

#include <unistd.h>
#include <filesystem>
#include <limits>

#include <gtest/gtest.h>

#include "dvpf/io/atomic_file.hpp"
#include "dvpf/io/demonstration_csv.hpp"
#include "dvpf/msg_codec/conversions.hpp"
#include "dvpf/planner/field_cache.hpp"
#include "dvpf/testing/temp_dir.hpp"
#include "dvpf/transport/inprocess.hpp"
#include "dvpf/transport/topics.hpp"
#include "test_fields.hpp"

namespace dvpf::planner {
namespace {

class PlannerNodeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    participant_ = transport::make_inprocess_participant(9);
    cmd_sub_ = participant_->create_subscriber<msg::VelocityCommand>(topics::kVelocityCommand,
                                                                     transport::Qos::sensor(1000));
    pose_pub_ = participant_->create_publisher<msg::PoseStamped>(topics::kPose, topics::pose_qos());
    belief_pub_ =
        participant_->create_publisher<msg::SparseBelief>(topics::kBelief, topics::pose_qos());
    field_pub_ =
        participant_->create_publisher<msg::PolicyField>(topics::kPolicyField, topics::model_qos());
  }
  void TearDown() override {
    node_.reset();
    cmd_sub_.reset();
    pose_pub_.reset();
    belief_pub_.reset();
    field_pub_.reset();
  }
  std::vector<msg::VelocityCommand> commands() {
    std::vector<msg::VelocityCommand> out;
    while (auto c = cmd_sub_->take()) out.push_back(*c);
    return out;
  }
  // The belief of the state (0, 0, 1 m, 0) on `l`, stamped `t_ns`.
  static msg::SparseBelief belief_at(const core::Lattice& l, std::int64_t t_ns) {
    const core::State4 s(0.0, 0.0, 1.0, 0.0);
    msg::Header h;
    h.stamp_ns = t_ns;
    return msg_codec::to_msg(core::SparseBelief::from_memberships(l.memberships(s)), l, s, h);
  }
  void publish_pose(std::int64_t t_ns, double x) {
    msg::PoseStamped p;
    p.header.stamp_ns = t_ns;
    p.x_m = x;
    p.z_m = 1.0;
    pose_pub_->publish(p);
  }

  std::unique_ptr<transport::Participant> participant_;
  std::unique_ptr<transport::Subscriber<msg::VelocityCommand>> cmd_sub_;
  std::unique_ptr<transport::Publisher<msg::PoseStamped>> pose_pub_;
  std::unique_ptr<transport::Publisher<msg::SparseBelief>> belief_pub_;
  std::unique_ptr<transport::Publisher<msg::PolicyField>> field_pub_;
  std::unique_ptr<PlannerNode> node_;
};

// Tests that expert mode commands at most control_rate_hz, stamps each command with its
// pose's stamp, and records the demonstration.
TEST_F(PlannerNodeTest, ExpertCommandsCarryThePoseStampAndAreRecorded) {
  PlannerParams p;
  p.planner.mode = PlannerMode::kExpert;
  p.input = PlannerInput::kPose;
  p.control_rate_hz = 50.0;
  const dvpf::testing::TempDir tmp("dvpf_planner_node");
  p.demo_file = tmp / "demo.csv";
  node_ = std::make_unique<PlannerNode>(p, *participant_);
  for (int k = 0; k < 100; ++k) publish_pose(k * 10'000'000LL, 0.0);  // 1 s at 100 Hz
  const auto c = commands();
  EXPECT_EQ(c.size(), 50U);  // every other pose
  EXPECT_EQ(c[1].header.stamp_ns, 20'000'000);
  const PlannerNodeStats s = node_->stats();
  EXPECT_EQ(s.inputs_throttled, 50U);
  EXPECT_EQ(s.commands_published, 50U);
  EXPECT_EQ(s.demo_rows, 50U);
  node_.reset();
  const io::RawTrajectory raw = io::read_demonstration_csv(p.demo_file);
  EXPECT_EQ(raw.t_s.size(), 50U);
}

// Tests that dvpf mode waits for the latched field, then commands from beliefs, and that an
// inconsistent belief (sizes) and a field outside the layout are counted and survived.
TEST_F(PlannerNodeTest, DvpfUsesTheFieldAndSurvivesBadMessages) {
  PlannerParams p;
  node_ = std::make_unique<PlannerNode>(p, *participant_);
  const core::LatticeSpec spec = testing::small_spec();
  const core::Lattice l(spec);
  const auto belief = [&](std::int64_t t_ns) { return belief_at(l, t_ns); };
  belief_pub_->publish(belief(0));
  EXPECT_TRUE(commands().empty());
  EXPECT_EQ(node_->stats().planner.waiting_for_field, 1U);

  msg::PolicyField bad;
  bad.lattice = msg_codec::to_msg(spec);
  bad.values_per_cell = 3;
  bad.values.assign(l.size() * 3, 0.0F);
  field_pub_->publish(bad);
  EXPECT_EQ(node_->stats().fields_rejected, 1U);

  const msg_codec::DecodedPolicyField f =
      testing::prefer_action(spec, static_cast<int>(core::Action::kPosY));
  field_pub_->publish(testing::field_message(l, f.q, 5));
  EXPECT_EQ(node_->stats().field_version, 5U);

  msg::SparseBelief inconsistent = belief(100'000'000);
  inconsistent.probabilities.pop_back();  // sizes differ: rejected by the transport
  belief_pub_->publish(inconsistent);
  belief_pub_->publish(belief(200'000'000));
  const auto c = commands();
  ASSERT_EQ(c.size(), 1U);
  EXPECT_EQ(c[0].header.stamp_ns, 200'000'000);
  EXPECT_GT(c[0].vy_mps, 0.0);
  const PlannerNodeStats s = node_->stats();
  EXPECT_EQ(s.inputs_rejected, 1U);
  EXPECT_NE(s.last_problem.find("SparseBelief"), std::string::npos) << s.last_problem;
}

// Tests the field cache: a field accepted over DDS is saved; a planner started later with the
// same cache flies it at once (before any field arrives: a reboot with the ground unreachable),
// a field then arriving over DDS replaces it and is saved; a corrupt cache is logged, counted
// and ignored (the planner waits for a field as without one).
TEST_F(PlannerNodeTest, FieldCacheFliesTheLastFieldAfterARestart) {
  const dvpf::testing::TempDir tmp("dvpf_planner_cache");
  const std::filesystem::path& dir = tmp.path();
  PlannerParams p;
  p.field_cache = dir / "field.dvpf";
  node_ = std::make_unique<PlannerNode>(p, *participant_);
  const core::LatticeSpec spec = testing::small_spec();
  const core::Lattice l(spec);
  // Limits and provenance are kept in the cache too (compared below).
  const msg::PolicyField plus_y = testing::field_message(
      l, testing::prefer_action(spec, static_cast<int>(core::Action::kPosY)).q, 7,
      {2.0, 1.0, 1.5, 0.0});
  field_pub_->publish(plus_y);
  EXPECT_EQ(node_->stats().field_version, 7U);
  ASSERT_TRUE(std::filesystem::is_regular_file(p.field_cache));
  msg::PolicyField cached = load_field_cache(p.field_cache);
  cached.header.frame_id = plus_y.header.frame_id;
  EXPECT_EQ(cached, plus_y);
  node_.reset();
  field_pub_.reset();  // the latched field is gone: only the cache has it

  participant_ = transport::make_inprocess_participant(10);
  cmd_sub_ = participant_->create_subscriber<msg::VelocityCommand>(topics::kVelocityCommand,
                                                                   transport::Qos::sensor(1000));
  belief_pub_ =
      participant_->create_publisher<msg::SparseBelief>(topics::kBelief, topics::pose_qos());
  node_ = std::make_unique<PlannerNode>(p, *participant_);
  EXPECT_EQ(node_->stats().fields_from_cache, 1U);
  EXPECT_EQ(node_->stats().field_version, 7U);
  const auto belief = [&](std::int64_t t_ns) { return belief_at(l, t_ns); };
  belief_pub_->publish(belief(0));
  auto c = commands();
  ASSERT_EQ(c.size(), 1U);
  EXPECT_GT(c[0].vy_mps, 0.0);  // the cached +y field flies
  // A new field over DDS replaces it and becomes the cache.
  field_pub_ =
      participant_->create_publisher<msg::PolicyField>(topics::kPolicyField, topics::model_qos());
  field_pub_->publish(testing::field_message(
      l, testing::prefer_action(spec, static_cast<int>(core::Action::kNegX)).q, 1));
  EXPECT_EQ(node_->stats().field_version, 1U);
  EXPECT_EQ(load_field_cache(p.field_cache).version, 1U);
  belief_pub_->publish(belief(200'000'000));
  c = commands();
  ASSERT_EQ(c.size(), 1U);
  EXPECT_LT(c[0].vx_mps, 0.0);
  node_.reset();

  // A corrupt cache: counted, the planner starts and waits for a field.
  io::write_file_atomic(p.field_cache, "DVPF-FIELD but not really");
  node_ = std::make_unique<PlannerNode>(p, *participant_);
  EXPECT_EQ(node_->stats().field_cache_failures, 1U);
  EXPECT_EQ(node_->stats().fields_from_cache, 0U);
  EXPECT_NE(node_->stats().last_problem.find("field.dvpf"), std::string::npos)
      << node_->stats().last_problem;
  node_.reset();
}

// Tests that the node takes the limits the vehicle advertises in its status and shapes the
// field's commands to them (direction kept), counting it; a status without limits changes
// nothing.
TEST_F(PlannerNodeTest, ShapesCommandsToTheLimitsTheVehicleAdvertises) {
  PlannerParams p;
  node_ = std::make_unique<PlannerNode>(p, *participant_);
  auto status_pub = participant_->create_publisher<msg::VehicleStatus>(topics::kVehicleStatus,
                                                                       topics::status_qos());
  const core::LatticeSpec spec = testing::small_spec();
  const core::Lattice l(spec);
  const auto belief = [&](std::int64_t t_ns) { return belief_at(l, t_ns); };
  const msg_codec::DecodedPolicyField f =
      testing::prefer_action(spec, static_cast<int>(core::Action::kPosY));
  field_pub_->publish(testing::field_message(l, f.q, 5));
  belief_pub_->publish(belief(0));
  auto c = commands();
  ASSERT_EQ(c.size(), 1U);
  const double unshaped = std::hypot(c[0].vx_mps, c[0].vy_mps);
  ASSERT_GT(unshaped, 1.0);  // the test field asks for one 0.5 m cell per 62.5 ms
  EXPECT_EQ(node_->stats().planner.commands_shaped, 0U);

  msg::VehicleStatus none;  // advertises no limits: ignored
  status_pub->publish(none);
  EXPECT_EQ(node_->stats().limit_updates, 0U);
  msg::VehicleStatus st;
  st.max_speed_xy_mps = 1.0;
  st.max_speed_z_mps = 0.5;
  st.max_yaw_rate_radps = 1.5;
  st.saturation_bound = 2.0;
  status_pub->publish(st);
  status_pub->publish(st);  // the same again: no update
  EXPECT_EQ(node_->stats().limit_updates, 1U);
  EXPECT_DOUBLE_EQ(node_->stats().limits.max_speed_xy_mps, 1.0);
  belief_pub_->publish(belief(100'000'000));
  c = commands();
  ASSERT_EQ(c.size(), 1U);
  EXPECT_NEAR(std::hypot(c[0].vx_mps, c[0].vy_mps), 1.0, 1e-9);
  EXPECT_GT(c[0].vy_mps, 0.0);
  const PlannerNodeStats s = node_->stats();
  EXPECT_EQ(s.planner.commands_shaped, 1U);
  EXPECT_EQ(s.planner.translation_scaled, 1U);
}

}  // namespace
}  // namespace dvpf::planner
