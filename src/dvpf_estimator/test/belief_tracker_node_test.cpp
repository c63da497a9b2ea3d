#include "dvpf/estimator/belief_tracker_node.hpp"

#include <cmath>
#include <limits>
#include <mutex>
#include <vector>

#include <gtest/gtest.h>

#include "dvpf/core/nominal_model.hpp"
#include "dvpf/msg_codec/conversions.hpp"
#include "dvpf/transport/inprocess.hpp"
#include "dvpf/transport/topics.hpp"

namespace dvpf::estimator {
namespace {

constexpr std::int64_t kPosePeriodNs = 10'000'000;  // 100 Hz

class BeliefTrackerNodeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    participant_ = transport::make_inprocess_participant(7);
    transport::SubscriberOptions<msg::SparseBelief> bo;
    bo.on_message = [this](const msg::SparseBelief& b) {
      std::lock_guard lock(mutex_);
      beliefs_.push_back(b);
    };
    belief_sub_ =
        participant_->create_subscriber<msg::SparseBelief>(topics::kBelief, topics::pose_qos(), bo);
    pose_pub_ = participant_->create_publisher<msg::PoseStamped>(topics::kPose, topics::pose_qos());
    model_pub_ = participant_->create_publisher<msg::TransitionModel>(topics::kTransitionModel,
                                                                      topics::model_qos());
  }
  void TearDown() override {
    node_.reset();
    belief_sub_.reset();
    pose_pub_.reset();
    model_pub_.reset();
  }
  void start(std::optional<core::DynamicsModel> model) {
    node_ = std::make_unique<BeliefTrackerNode>(params_, std::move(model), *participant_);
  }
  void publish_pose(std::int64_t t_ns, double x, double y, double z, double yaw) {
    msg::PoseStamped p;
    p.header.stamp_ns = t_ns;
    p.x_m = x;
    p.y_m = y;
    p.z_m = z;
    p.yaw_rad = yaw;
    pose_pub_->publish(p);
  }
  std::vector<msg::SparseBelief> beliefs() {
    std::lock_guard lock(mutex_);
    return beliefs_;
  }

  BeliefTrackerParams params_;
  std::unique_ptr<transport::Participant> participant_;
  std::unique_ptr<transport::Subscriber<msg::SparseBelief>> belief_sub_;
  std::unique_ptr<transport::Publisher<msg::PoseStamped>> pose_pub_;
  std::unique_ptr<transport::Publisher<msg::TransitionModel>> model_pub_;
  std::unique_ptr<BeliefTrackerNode> node_;
  std::mutex mutex_;
  std::vector<msg::SparseBelief> beliefs_;
};

// Tests that poses at 100 Hz give one belief per filter step whose mean follows the pose and
// whose stamp is the stamp of a pose.
TEST_F(BeliefTrackerNodeTest, PublishesBeliefsAtTheFilterRate) {
  start(core::nominal_dynamics_model(params_.lattice, params_.dt_s, 0.6));
  for (int k = 0; k <= 100; ++k) publish_pose(k * kPosePeriodNs, 0.01 * k, 0.2, 1.0, 0.1);
  const auto b = beliefs();
  // 1 s of poses at a 62.5 ms step: 16 or 17 beliefs.
  ASSERT_GE(b.size(), 15U);
  ASSERT_LE(b.size(), 18U);
  EXPECT_EQ(b.back().header.stamp_ns % kPosePeriodNs, 0);
  const double cell =
      (params_.lattice.x.max_m - params_.lattice.x.min_m) / (params_.lattice.x.bins - 1);
  const double x_at = static_cast<double>(b.back().header.stamp_ns) / kPosePeriodNs * 0.01;
  EXPECT_NEAR(b.back().mean_x_m, x_at, cell);
  EXPECT_NEAR(b.back().mean_y_m, 0.2, cell);
  EXPECT_EQ(node_->stats().beliefs_published, b.size());
}

// Tests that a NaN pose is rejected by the transport, counted and survived.
TEST_F(BeliefTrackerNodeTest, SurvivesAndCountsNanPoses) {
  start(core::nominal_dynamics_model(params_.lattice, params_.dt_s, 0.6));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  publish_pose(0, 0.0, 0.0, 1.0, 0.0);
  publish_pose(kPosePeriodNs, nan, 0.0, 1.0, 0.0);
  publish_pose(2 * kPosePeriodNs, 0.0, 0.0, 1.0, nan);
  for (int k = 3; k < 20; ++k) publish_pose(k * kPosePeriodNs, 0.0, 0.0, 1.0, 0.0);
  const BeliefTrackerNodeStats s = node_->stats();
  EXPECT_EQ(s.poses_rejected, 2U);
  EXPECT_EQ(s.poses_received, 20U);
  EXPECT_GE(s.beliefs_published, 2U);
  EXPECT_NE(s.last_problem.find("not finite"), std::string::npos) << s.last_problem;
}

// Tests that time going backwards is rejected by the tracker and counted.
TEST_F(BeliefTrackerNodeTest, CountsPosesGoingBackInTime) {
  start(core::nominal_dynamics_model(params_.lattice, params_.dt_s, 0.6));
  publish_pose(10 * kPosePeriodNs, 0.0, 0.0, 1.0, 0.0);
  publish_pose(5 * kPosePeriodNs, 0.0, 0.0, 1.0, 0.0);
  EXPECT_EQ(node_->stats().poses_rejected, 1U);
}

// Tests that without a model no belief is published until a model message arrives, and that
// a model the core refuses (a kernel not summing to 1) is counted and ignored.
TEST_F(BeliefTrackerNodeTest, WaitsForAModelAndRejectsBadModels) {
  start(std::nullopt);
  for (int k = 0; k < 20; ++k) publish_pose(k * kPosePeriodNs, 0.0, 0.0, 1.0, 0.0);
  EXPECT_TRUE(beliefs().empty());
  EXPECT_FALSE(node_->stats().has_model);

  msg::TransitionModel bad =
      msg_codec::to_msg(core::nominal_dynamics_model(params_.lattice, 0.05, 0.5), 3);
  bad.kernels[5] = 0.7;  // kernel 0 sums to 1.7
  model_pub_->publish(bad);
  EXPECT_EQ(node_->stats().models_rejected, 1U);
  EXPECT_FALSE(node_->stats().has_model);

  model_pub_->publish(
      msg_codec::to_msg(core::nominal_dynamics_model(params_.lattice, 0.05, 0.5), 4));
  EXPECT_TRUE(node_->stats().has_model);
  EXPECT_EQ(node_->stats().model_version, 4U);
  for (int k = 20; k < 40; ++k) publish_pose(k * kPosePeriodNs, 0.0, 0.0, 1.0, 0.0);
  EXPECT_GE(beliefs().size(), 3U);
}

// Tests that a model on another lattice replaces the lattice of the published belief.
TEST_F(BeliefTrackerNodeTest, ModelOnAnotherLatticeChangesTheBelief) {
  start(core::nominal_dynamics_model(params_.lattice, params_.dt_s, 0.6));
  core::LatticeSpec other = params_.lattice;
  other.x.bins = 20;
  model_pub_->publish(msg_codec::to_msg(core::nominal_dynamics_model(other, params_.dt_s, 0.6), 9));
  for (int k = 0; k < 20; ++k) publish_pose(k * kPosePeriodNs, 0.0, 0.0, 1.0, 0.0);
  ASSERT_FALSE(beliefs().empty());
  EXPECT_EQ(beliefs().back().lattice.x_bins, 20);
}

}  // namespace
}  // namespace dvpf::estimator
