// Safe model updates: each field check refuses what it should (and the flying field stays),
// and each update policy (immediate, safe_moment, operator) installs a checked field when it
// should; the field approval service answers over the transport.
#include "dvpf/planner/field_update.hpp"

#include <filesystem>

#include <gtest/gtest.h>

#include "dvpf/io/atomic_file.hpp"
#include "dvpf/io/section_file.hpp"
#include "dvpf/msg_codec/conversions.hpp"
#include "dvpf/planner/field_cache.hpp"
#include "dvpf/planner/planner_node.hpp"
#include "dvpf/testing/temp_dir.hpp"
#include "dvpf/transport/inprocess.hpp"
#include "dvpf/transport/service.hpp"
#include "dvpf/transport/topics.hpp"
#include "test_fields.hpp"

namespace dvpf::planner {
namespace {

msg_codec::DecodedPolicyField good_field() {
  msg_codec::DecodedPolicyField f =
      testing::prefer_action(testing::small_spec(), static_cast<int>(core::Action::kPosY));
  f.provenance = testing::test_provenance();
  f.parameters.limits = {1.0, 0.5, 1.0, 0.0};
  return f;
}

// Tests every reason check_field refuses a field for, naming the check, and that the options
// switch the optional ones off.
TEST(FieldCheckTest, RefusesEachReasonAndNamesTheCheck) {
  const FieldCheckOptions strict;
  const core::VehicleLimits vehicle{1.0, 0.5, 1.0, 0.0};
  EXPECT_TRUE(check_field(good_field(), strict, vehicle).ok());
  EXPECT_TRUE(check_field(good_field(), strict, {}).ok());  // a planner without limits

  FieldCheckOptions lattice = strict;
  lattice.lattice = testing::small_spec();
  EXPECT_TRUE(check_field(good_field(), lattice, vehicle).ok());
  lattice.lattice->x.bins = 10;
  FieldCheck c = check_field(good_field(), lattice, vehicle);
  EXPECT_EQ(c.check, "lattice");
  EXPECT_NE(c.reason.find("x 10"), std::string::npos) << c.reason;

  msg_codec::DecodedPolicyField f = good_field();
  f.parameters.limits.max_speed_xy_mps = 1.5;  // shaped for a faster vehicle
  c = check_field(f, strict, vehicle);
  EXPECT_EQ(c.check, "limits");
  EXPECT_NE(c.reason.find("max_speed_xy_mps 1.5 is above the planner's 1"), std::string::npos)
      << c.reason;
  f = good_field();
  f.parameters.limits.max_yaw_rate_radps = 0.0;  // shaped for no yaw-rate limit
  c = check_field(f, strict, vehicle);
  EXPECT_EQ(c.check, "limits");
  EXPECT_NE(c.reason.find("no max_yaw_rate_radps"), std::string::npos) << c.reason;
  FieldCheckOptions lenient = strict;
  lenient.require_limits = false;
  EXPECT_TRUE(check_field(f, lenient, vehicle).ok());
  f.parameters.limits.max_speed_z_mps = 0.75;  // above: refused even when not required
  EXPECT_EQ(check_field(f, lenient, vehicle).check, "limits");

  f = good_field();
  f.provenance.learner_version.clear();
  c = check_field(f, strict, vehicle);
  EXPECT_EQ(c.check, "provenance");
  EXPECT_NE(c.reason.find("no learner version"), std::string::npos) << c.reason;
  f = good_field();
  f.provenance.demonstrations.clear();
  c = check_field(f, strict, vehicle);
  EXPECT_EQ(c.check, "provenance");
  EXPECT_NE(c.reason.find("no demonstrations"), std::string::npos) << c.reason;
  f = good_field();
  f.provenance.demonstrations[0].digest.clear();
  EXPECT_EQ(check_field(f, strict, vehicle).check, "provenance");
  FieldCheckOptions no_prov = strict;
  no_prov.require_provenance = false;
  EXPECT_TRUE(check_field(f, no_prov, vehicle).ok());

  EXPECT_TRUE(safe_mode_for_update(static_cast<std::uint8_t>(msg::VehicleMode::kHold)));
  EXPECT_TRUE(safe_mode_for_update(static_cast<std::uint8_t>(msg::VehicleMode::kLanded)));
  EXPECT_FALSE(safe_mode_for_update(static_cast<std::uint8_t>(msg::VehicleMode::kFlying)));
  EXPECT_FALSE(safe_mode_for_update(static_cast<std::uint8_t>(msg::VehicleMode::kLanding)));
  EXPECT_THROW(parse_field_update("later"), std::invalid_argument);
}

class FieldUpdateNodeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    participant_ = transport::make_inprocess_participant(31);
    field_pub_ =
        participant_->create_publisher<msg::PolicyField>(topics::kPolicyField, topics::model_qos());
    status_pub_ = participant_->create_publisher<msg::VehicleStatus>(topics::kVehicleStatus,
                                                                     topics::status_qos());
  }
  void TearDown() override {
    node_.reset();
    field_pub_.reset();
    status_pub_.reset();
  }
  // A checked field of `version` preferring +y (even) or -x (odd).
  msg::PolicyField field(std::uint64_t version, const core::VehicleLimits& limits = {}) {
    const core::Action a = version % 2 == 0 ? core::Action::kPosY : core::Action::kNegX;
    return testing::field_message(
        lattice_, testing::prefer_action(lattice_.spec(), static_cast<int>(a)).q, version, limits);
  }
  void status(msg::VehicleMode mode, const core::VehicleLimits& limits = {}) {
    msg::VehicleStatus s;
    s.mode = static_cast<std::uint8_t>(mode);
    s.max_speed_xy_mps = limits.max_speed_xy_mps;
    s.max_speed_z_mps = limits.max_speed_z_mps;
    s.max_yaw_rate_radps = limits.max_yaw_rate_radps;
    s.max_accel_mps2 = limits.max_accel_mps2;
    status_pub_->publish(s);
  }
  msg::FieldApproval approval(std::uint64_t version, bool approve) {
    msg::FieldApproval a;
    a.correlation = {"op", ++approval_id_};
    a.version = version;
    a.approve = approve;
    a.operator_name = "tester";
    return a;
  }

  core::Lattice lattice_{testing::small_spec()};
  std::unique_ptr<transport::Participant> participant_;
  std::unique_ptr<transport::Publisher<msg::PolicyField>> field_pub_;
  std::unique_ptr<transport::Publisher<msg::VehicleStatus>> status_pub_;
  std::unique_ptr<PlannerNode> node_;
  std::uint64_t approval_id_ = 0;
};

// Tests that a refused field is counted with its check, the flying field stays, and the next
// good field flies (immediate): provenance missing, lattice not the configured one, limits
// above the vehicle's.
TEST_F(FieldUpdateNodeTest, RefusedFieldsAreCountedAndTheFlyingOneStays) {
  PlannerParams p;
  p.field_check.lattice = testing::small_spec();
  node_ = std::make_unique<PlannerNode>(p, *participant_);
  status(msg::VehicleMode::kFlying, {1.0, 0.5, 1.0, 0.0});
  field_pub_->publish(field(1, {1.0, 0.5, 1.0, 0.0}));
  ASSERT_EQ(node_->stats().field_version, 1U) << node_->stats().last_problem;

  msg::PolicyField anonymous = field(2, {1.0, 0.5, 1.0, 0.0});
  anonymous.provenance = {};
  field_pub_->publish(anonymous);
  PlannerNodeStats s = node_->stats();
  EXPECT_EQ(s.field_version, 1U);
  EXPECT_EQ(s.fields_rejected, 1U);
  EXPECT_EQ(s.fields_check_failed, 1U);
  EXPECT_EQ(s.last_field_check.rfind("provenance: ", 0), 0U) << s.last_field_check;
  EXPECT_NE(s.last_problem.find("version 2 refused by the field check 'provenance'"),
            std::string::npos)
      << s.last_problem;

  core::LatticeSpec other = testing::small_spec();
  other.z.max_m = 3.0;
  const core::Lattice ol(other);
  field_pub_->publish(testing::field_message(
      ol, testing::prefer_action(other, static_cast<int>(core::Action::kPosX)).q, 3,
      {1.0, 0.5, 1.0, 0.0}));
  s = node_->stats();
  EXPECT_EQ(s.fields_check_failed, 2U);
  EXPECT_EQ(s.last_field_check.rfind("lattice: ", 0), 0U) << s.last_field_check;

  field_pub_->publish(field(4, {2.0, 0.5, 1.0, 0.0}));  // shaped for 2 m/s, vehicle flies 1
  s = node_->stats();
  EXPECT_EQ(s.fields_check_failed, 3U);
  EXPECT_EQ(s.last_field_check.rfind("limits: ", 0), 0U) << s.last_field_check;
  EXPECT_EQ(s.field_version, 1U);

  field_pub_->publish(field(6, {0.8, 0.5, 1.0, 0.0}));  // within the vehicle's: flies
  s = node_->stats();
  EXPECT_EQ(s.field_version, 6U);
  EXPECT_EQ(s.fields_rejected, 3U);
  EXPECT_EQ(s.fields_installed, 2U);
  EXPECT_EQ(s.fields_pending, 0U);
  EXPECT_EQ(s.field_provenance, testing::test_provenance());
}

// Tests safe_moment: the first field flies at once (none flying); later ones wait pending
// while the vehicle flies or lands, a newer one supersedes the pending one, and the pending
// one is installed when the vehicle holds.
TEST_F(FieldUpdateNodeTest, SafeMomentHoldsAFieldUntilTheVehicleIsNotFlying) {
  PlannerParams p;
  p.field_update = FieldUpdate::kSafeMoment;
  node_ = std::make_unique<PlannerNode>(p, *participant_);
  field_pub_->publish(field(1));
  EXPECT_EQ(node_->stats().field_version, 1U);  // no field yet: a safe moment
  field_pub_->publish(field(2));                // no status yet, a field flies: pending
  PlannerNodeStats s = node_->stats();
  EXPECT_EQ(s.field_version, 1U);
  EXPECT_EQ(s.pending_version, 2U);
  EXPECT_EQ(s.fields_pending, 1U);
  status(msg::VehicleMode::kFlying);
  EXPECT_EQ(node_->stats().field_version, 1U);
  field_pub_->publish(field(3));
  s = node_->stats();
  EXPECT_EQ(s.pending_version, 3U);
  EXPECT_EQ(s.fields_superseded, 1U);
  status(msg::VehicleMode::kLanding);
  EXPECT_EQ(node_->stats().field_version, 1U);
  status(msg::VehicleMode::kHold);
  s = node_->stats();
  EXPECT_EQ(s.field_version, 3U);
  EXPECT_EQ(s.pending_version, 0U);
  EXPECT_EQ(s.fields_installed, 2U);
  EXPECT_EQ(s.fields_pending, 2U);
  EXPECT_EQ(s.fields_superseded, 1U);
  // While the vehicle holds, a new field goes in at once.
  field_pub_->publish(field(4));
  EXPECT_EQ(node_->stats().field_version, 4U);
  EXPECT_EQ(node_->stats().fields_pending, 2U);
}

// Tests operator: a checked field waits for the operator (the first one too); approving
// another version is refused with the pending one named, approving the pending one installs
// it (and saves the cache), discarding keeps the flying one, and an approval with nothing
// pending is refused; the same over the approval service with a ServiceClient.
TEST_F(FieldUpdateNodeTest, OperatorApprovesTheRightVersionOnly) {
  const dvpf::testing::TempDir tmp("dvpf_planner_approval");
  PlannerParams p;
  p.field_update = FieldUpdate::kOperator;
  p.field_cache = tmp / "field.dvpf";
  node_ = std::make_unique<PlannerNode>(p, *participant_);
  field_pub_->publish(field(1));
  EXPECT_EQ(node_->stats().field_version, 0U);
  EXPECT_EQ(node_->stats().pending_version, 1U);
  EXPECT_FALSE(std::filesystem::exists(p.field_cache));

  msg::FieldApprovalReply r = node_->on_approval(approval(2, true));
  EXPECT_FALSE(r.accepted);
  EXPECT_NE(r.message.find("version 2 is not the pending field (pending: 1"), std::string::npos)
      << r.message;
  EXPECT_EQ(r.pending_version, 1U);
  EXPECT_EQ(node_->stats().field_version, 0U);

  r = node_->on_approval(approval(1, true));
  EXPECT_TRUE(r.accepted) << r.message;
  EXPECT_EQ(r.flying_version, 1U);
  EXPECT_EQ(r.pending_version, 0U);
  EXPECT_EQ(node_->stats().field_version, 1U);
  ASSERT_TRUE(std::filesystem::exists(p.field_cache));
  EXPECT_EQ(load_field_cache(p.field_cache).provenance, testing::test_provenance());

  field_pub_->publish(field(2));
  EXPECT_EQ(node_->stats().pending_version, 2U);
  r = node_->on_approval(approval(2, false));
  EXPECT_TRUE(r.accepted) << r.message;
  EXPECT_EQ(r.flying_version, 1U);
  EXPECT_EQ(node_->stats().fields_discarded, 1U);
  r = node_->on_approval(approval(2, true));
  EXPECT_FALSE(r.accepted);
  EXPECT_NE(r.message.find("no policy field is pending"), std::string::npos) << r.message;

  // Over the service topics.
  field_pub_->publish(field(3));
  transport::ServiceClient<msg::FieldApproval, msg::FieldApprovalReply> client(
      *participant_, topics::kFieldApprovalService, "op-client");
  ASSERT_TRUE(client.wait_for_server(std::chrono::seconds(5)));
  msg::FieldApproval wrong;
  wrong.version = 7;
  wrong.approve = true;
  const std::uint64_t id1 = client.send(wrong);
  const auto wrong_reply = client.wait_reply(id1, std::chrono::seconds(5));
  ASSERT_TRUE(wrong_reply.has_value());
  EXPECT_FALSE(wrong_reply->accepted);
  EXPECT_EQ(wrong_reply->pending_version, 3U);
  msg::FieldApproval right = wrong;
  right.version = 3;
  const std::uint64_t id2 = client.send(right);
  const auto right_reply = client.wait_reply(id2, std::chrono::seconds(5));
  ASSERT_TRUE(right_reply.has_value());
  EXPECT_TRUE(right_reply->accepted) << right_reply->message;
  const PlannerNodeStats s = node_->stats();
  EXPECT_EQ(s.field_version, 3U);
  EXPECT_EQ(s.approvals_accepted, 3U);
  EXPECT_EQ(s.approvals_refused, 3U);
  EXPECT_EQ(s.fields_installed, 2U);
  EXPECT_EQ(load_field_cache(p.field_cache).version, 3U);
}

// Tests that an approval to a planner that does not wait for operators is refused, saying so.
TEST_F(FieldUpdateNodeTest, ApprovalWithoutOperatorModeIsRefused) {
  PlannerParams p;
  node_ = std::make_unique<PlannerNode>(p, *participant_);
  field_pub_->publish(field(1));
  EXPECT_EQ(node_->stats().field_version, 1U);
  const msg::FieldApprovalReply r = node_->on_approval(approval(1, true));
  EXPECT_FALSE(r.accepted);
  EXPECT_NE(r.message.find("field_update is immediate"), std::string::npos) << r.message;
  EXPECT_EQ(r.flying_version, 1U);
}

// Tests that the field cache keeps a field's limits and provenance, and that a cached field
// goes through the checks (a planner whose limits it exceeds does not fly it).
TEST_F(FieldUpdateNodeTest, CachedFieldKeepsItsProvenanceAndIsChecked) {
  const dvpf::testing::TempDir tmp("dvpf_planner_cache_prov");
  const msg::PolicyField f = field(5, {1.0, 0.5, 1.0, 0.0});
  save_field_cache(tmp / "field.dvpf", f);
  msg::PolicyField back = load_field_cache(tmp / "field.dvpf");
  back.header.frame_id = f.header.frame_id;
  EXPECT_EQ(back, f);
  PlannerParams p;
  p.field_cache = tmp / "field.dvpf";
  p.planner.limits = {0.5, 0.5, 1.0, 0.0};  // slower than the field was shaped for
  node_ = std::make_unique<PlannerNode>(p, *participant_);
  const PlannerNodeStats s = node_->stats();
  EXPECT_EQ(s.fields_from_cache, 0U);
  EXPECT_EQ(s.field_cache_failures, 1U);
  EXPECT_NE(s.last_problem.find("field check 'limits'"), std::string::npos) << s.last_problem;
}

// Tests that a version-1 field cache (before limits and provenance) still loads, without
// either, and is then refused by the provenance check (counted), unless it is not required.
TEST_F(FieldUpdateNodeTest, VersionOneCacheLoadsAndIsJudgedByTheChecks) {
  const dvpf::testing::TempDir tmp("dvpf_planner_cache_v1");
  const msg::PolicyField f = field(4);
  io::SectionFileWriter w(std::string(kFieldCacheMagic), 1);
  const msg::LatticeSpec& l = f.lattice;
  w.add_f64("lattice_bounds", {3, 2},
            std::vector<double>{l.x_min_m, l.x_max_m, l.y_min_m, l.y_max_m, l.z_min_m, l.z_max_m});
  w.add_i64("lattice_bins", {4},
            std::vector<std::int64_t>{l.x_bins, l.y_bins, l.z_bins, l.yaw_bins});
  w.add_i64("version", {1}, std::vector<std::int64_t>{4});
  w.add_i64("stamp_ns", {1}, std::vector<std::int64_t>{0});
  w.add_i64("values_per_cell", {1}, std::vector<std::int64_t>{f.values_per_cell});
  w.add_f32("values", {f.values.size()}, f.values);
  w.add_f64("parameters", {7}, std::vector<double>(7, 0.0));
  io::write_file_atomic(tmp / "field.dvpf", w.bytes());
  const msg::PolicyField old = load_field_cache(tmp / "field.dvpf");
  EXPECT_EQ(old.values, f.values);
  EXPECT_EQ(old.provenance, msg::Provenance{});
  EXPECT_EQ(old.limits, msg::VehicleLimits{});

  PlannerParams p;
  p.field_cache = tmp / "field.dvpf";
  node_ = std::make_unique<PlannerNode>(p, *participant_);
  EXPECT_EQ(node_->stats().fields_from_cache, 0U);
  EXPECT_NE(node_->stats().last_problem.find("field check 'provenance'"), std::string::npos)
      << node_->stats().last_problem;
  node_.reset();
  p.field_check.require_provenance = false;
  node_ = std::make_unique<PlannerNode>(p, *participant_);
  EXPECT_EQ(node_->stats().fields_from_cache, 1U);
  EXPECT_EQ(node_->stats().field_version, 4U);
}

}  // namespace
}  // namespace dvpf::planner
