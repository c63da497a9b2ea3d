// The learner service on the in-process transport: the three request kinds end to end, the
// latched model and field, progress, and error replies for bad requests.
#include "dvpf/learner/learner_service.hpp"

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <regex>
#include <thread>

#include <gtest/gtest.h>

#include "dvpf/io/atomic_file.hpp"
#include "dvpf/io/policy_file.hpp"
#include "dvpf/msg_codec/conversions.hpp"
#include "dvpf/msg_codec/policy_field_codec.hpp"
#include "dvpf/msg_codec/provenance.hpp"
#include "dvpf/transport/inprocess.hpp"
#include "dvpf/transport/service.hpp"
#include "dvpf/transport/topics.hpp"
#include "test_util.hpp"

namespace dvpf::learner {
namespace {

constexpr int kDomain = 17;  // in-process bus of this test

class LearnerServiceTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::random_device rd;
    dir_ = std::filesystem::temp_directory_path() / ("dvpf_learner_svc_" + std::to_string(rd()));
    std::filesystem::create_directories(dir_);
    testing::write_circle_csv(dir_ / "circle.csv", 1500);
    testing::write_small_config(dir_ / "small.yaml", 3);
    params_ = parse_learner_service_params(
        "config: small.yaml\nreward: {epochs: 4, gamma: 0.9}\nevaluate: {seeds: 2}\n", "test.yaml",
        dir_);
    params_.output_dir = dir_ / "out";
    participant_ = transport::make_inprocess_participant(kDomain);
    progress_sub_ = participant_->create_subscriber<msg::LearnerProgress>(
        transport::progress_topic(topics::kLearnerService), transport::Qos::status(1000));
    service_ = std::make_unique<LearnerService>(params_, *participant_);
  }
  void TearDown() override {
    service_.reset();
    progress_sub_.reset();
    participant_.reset();
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  msg::LearnerRequest request(msg::LearnerRequestKind kind,
                              std::vector<msg::KeyValue> parameters = {}) {
    msg::LearnerRequest r;
    r.correlation = {"test", ++id_};
    r.kind = static_cast<std::uint8_t>(kind);
    r.demonstration_files = {(dir_ / "circle.csv").string()};
    r.parameters = std::move(parameters);
    return r;
  }
  static double metric(const msg::LearnerReply& r, const std::string& name) {
    for (const msg::Metric& m : r.metrics) {
      if (m.name == name) return m.value;
    }
    ADD_FAILURE() << "no metric " << name;
    return std::nan("");
  }

  std::filesystem::path dir_;
  LearnerServiceParams params_;
  std::unique_ptr<transport::Participant> participant_;
  std::unique_ptr<transport::Subscriber<msg::LearnerProgress>> progress_sub_;
  std::unique_ptr<LearnerService> service_;
  std::uint64_t id_ = 0;
};

// Tests transition -> reward -> plan: files written, metrics replied, progress with the
// request's correlation, the model and the field latched in the planner's layout.
TEST_F(LearnerServiceTest, LearnsTransitionRewardAndPlans) {
  const msg::LearnerReply t = service_->handle(request(msg::LearnerRequestKind::kLearnTransition));
  ASSERT_TRUE(t.success) << t.error_message;
  EXPECT_EQ(t.correlation.request_id, 1u);
  EXPECT_EQ(t.result_path, (dir_ / "out" / "transition.dvpf").string());
  EXPECT_GT(metric(t, "table1_all"), 0.5);
  EXPECT_TRUE(std::filesystem::exists(dir_ / "out" / "transition.json"));
  int progress = 0;
  while (auto p = progress_sub_->take()) {
    EXPECT_EQ(p->correlation.request_id, 1u);
    EXPECT_EQ(p->stage, "transition");
    ++progress;
  }
  EXPECT_EQ(progress, 3);
  // A late joiner still gets the latched model.
  auto model_sub = participant_->create_subscriber<msg::TransitionModel>(topics::kTransitionModel,
                                                                         topics::model_qos());
  const auto model = model_sub->take();
  ASSERT_TRUE(model.has_value());
  EXPECT_EQ(model->version, 1u);
  EXPECT_EQ(model->lattice.x_bins, 17);

  const msg::LearnerReply r = service_->handle(request(msg::LearnerRequestKind::kLearnReward));
  ASSERT_TRUE(r.success) << r.error_message;
  EXPECT_GT(metric(r, "dvpf_final_loss"), 0.0);
  const io::PolicyBundle policy = io::load_policy(r.result_path);
  auto field_sub =
      participant_->create_subscriber<msg::PolicyField>(topics::kPolicyField, topics::model_qos());
  const auto field = field_sub->take();
  ASSERT_TRUE(field.has_value());
  const msg_codec::DecodedPolicyField decoded = msg_codec::decode_policy_field(*field);
  EXPECT_EQ(decoded.lattice, policy.dynamics.lattice);
  EXPECT_EQ(decoded.q, policy.dvpf.q);
  ASSERT_TRUE(decoded.has_speed_model());
  EXPECT_NEAR(decoded.speed_weight[100], policy.speed.weight[100], 1e-6);
  std::vector<std::string> stages;
  while (auto p = progress_sub_->take()) stages.push_back(p->stage);
  ASSERT_EQ(stages.size(), 8u);
  EXPECT_EQ(stages.front(), "reward dvpf");
  EXPECT_EQ(stages.back(), "reward vanilla");

  const msg::LearnerReply e =
      service_->handle(request(msg::LearnerRequestKind::kPlan, {{"field", "vanilla"}}));
  ASSERT_TRUE(e.success) << e.error_message;
  EXPECT_EQ(e.result_path, (dir_ / "out" / "table2.json").string());
  EXPECT_EQ(metric(e, "rollouts"), 2.0);
  EXPECT_GT(metric(e, "vanilla_deviation"), 0.0);
  EXPECT_EQ(metric(e, "field_version"), 2.0);
  const auto vanilla = field_sub->take();
  ASSERT_TRUE(vanilla.has_value());
  EXPECT_EQ(msg_codec::decode_policy_field(*vanilla).q, policy.vanilla.q);
  EXPECT_EQ(service_->stats().succeeded, 3u);
}

// Tests persistence: a service with persist_dir keeps the last model and field; a new service
// on the same folder (a restarted ground station) republishes both, latched, and serves a
// reward request without a new transition model; the field kind asked for last is kept; a
// corrupt file is skipped with the service still starting; without persist_dir nothing is
// published at start.
TEST_F(LearnerServiceTest, PersistedModelAndFieldSurviveARestart) {
  LearnerServiceParams persistent = params_;
  persistent.persist_dir = dir_ / "state";
  service_ = std::make_unique<LearnerService>(persistent, *participant_);
  ASSERT_TRUE(service_->handle(request(msg::LearnerRequestKind::kLearnTransition)).success);
  ASSERT_TRUE(service_->handle(request(msg::LearnerRequestKind::kLearnReward)).success);
  ASSERT_TRUE(
      service_->handle(request(msg::LearnerRequestKind::kPlan, {{"field", "vanilla"}})).success);
  EXPECT_TRUE(std::filesystem::is_regular_file(dir_ / "state" / "last_transition.dvpf"));
  EXPECT_TRUE(std::filesystem::is_regular_file(dir_ / "state" / "last_policy.dvpf"));
  const io::PolicyBundle learned = io::load_policy(dir_ / "state" / "last_policy.dvpf");
  service_.reset();
  progress_sub_.reset();  // it lives on the old participant

  // A restart on a fresh bus: the model and the vanilla field arrive without any request.
  participant_ = transport::make_inprocess_participant(kDomain + 1);
  service_ = std::make_unique<LearnerService>(persistent, *participant_);
  auto model_sub = participant_->create_subscriber<msg::TransitionModel>(topics::kTransitionModel,
                                                                         topics::model_qos());
  auto field_sub =
      participant_->create_subscriber<msg::PolicyField>(topics::kPolicyField, topics::model_qos());
  const auto model = model_sub->take();
  ASSERT_TRUE(model.has_value());
  EXPECT_EQ(model->version, 1u);
  const auto field = field_sub->take();
  ASSERT_TRUE(field.has_value());
  EXPECT_EQ(msg_codec::decode_policy_field(*field).q, learned.vanilla.q);
  EXPECT_EQ(service_->stats().models_published, 1u);
  EXPECT_EQ(service_->stats().fields_published, 1u);
  // The restored model serves a reward request (no 'transition' parameter, none learned).
  const msg::LearnerReply r = service_->handle(request(msg::LearnerRequestKind::kLearnReward));
  EXPECT_TRUE(r.success) << r.error_message;
  service_.reset();
  model_sub.reset();
  field_sub.reset();

  // Corrupt files: logged and skipped, the service starts and publishes nothing.
  io::write_file_atomic(dir_ / "state" / "last_transition.dvpf", "not a model");
  io::write_file_atomic(dir_ / "state" / "last_policy.dvpf", "not a policy");
  participant_ = transport::make_inprocess_participant(kDomain + 2);
  service_ = std::make_unique<LearnerService>(persistent, *participant_);
  EXPECT_EQ(service_->stats().models_published, 0u);
  EXPECT_EQ(service_->stats().fields_published, 0u);
  const msg::LearnerReply no_model =
      service_->handle(request(msg::LearnerRequestKind::kLearnReward));
  EXPECT_FALSE(no_model.success);
  EXPECT_NE(no_model.error_message.find("no transition model"), std::string::npos)
      << no_model.error_message;
  service_.reset();

  // Without persist_dir a service starts empty even beside a state folder.
  participant_ = transport::make_inprocess_participant(kDomain + 3);
  service_ = std::make_unique<LearnerService>(params_, *participant_);
  EXPECT_EQ(service_->stats().models_published, 0u);
}

// Tests provenance: the published model and field say which learner version made them, in
// which job, for which request, from which demonstrations (name, steps, FNV-1a 64 of the
// file's bytes); the field carries the vehicle limits its speed model was shaped within; the
// provenance is written beside the model and policy files and survives a restart of the
// service (persist_dir) and a plan request of a policy file.
TEST_F(LearnerServiceTest, PublishedModelsCarryTheirProvenance) {
  LearnerServiceParams persistent = params_;
  persistent.persist_dir = dir_ / "state";
  persistent.reward.vehicle_limits = {1.5, 0.75, 2.0, 0.0};
  service_.reset();
  service_ = std::make_unique<LearnerService>(persistent, *participant_);
  const std::string digest =
      msg_codec::fnv1a64_digest(msg_codec::fnv1a64(io::read_file(dir_ / "circle.csv")));
  ASSERT_EQ(digest.size(), 8u + 16u);

  const msg::LearnerReply t = service_->handle(request(msg::LearnerRequestKind::kLearnTransition));
  ASSERT_TRUE(t.success) << t.error_message;
  auto model_sub = participant_->create_subscriber<msg::TransitionModel>(topics::kTransitionModel,
                                                                         topics::model_qos());
  const auto model = model_sub->take();
  ASSERT_TRUE(model.has_value());
  const msg::Provenance& mp = model->provenance;
  EXPECT_EQ(mp.learner_version, DVPF_EXPECTED_LEARNER_VERSION);
  EXPECT_EQ(mp.learner_version.rfind("0.1.0", 0), 0u) << mp.learner_version;
  EXPECT_EQ(mp.job, "learn transition");
  EXPECT_EQ(mp.request, (msg::Correlation{"test", 1}));
  EXPECT_FALSE(mp.host.empty());
  EXPECT_GT(mp.created_ns, 0);
  ASSERT_EQ(mp.demonstrations.size(), 1u);
  EXPECT_EQ(mp.demonstrations[0].name, "circle.csv");
  EXPECT_EQ(mp.demonstrations[0].digest, digest);
  // 1500 rows at 100 Hz resampled to the 1/16 s step: about 15 s / 0.0625 s = 240 steps.
  EXPECT_GT(mp.demonstrations[0].steps, 200u);
  EXPECT_LT(mp.demonstrations[0].steps, 1500u);

  const msg::LearnerReply r = service_->handle(request(msg::LearnerRequestKind::kLearnReward));
  ASSERT_TRUE(r.success) << r.error_message;
  auto field_sub =
      participant_->create_subscriber<msg::PolicyField>(topics::kPolicyField, topics::model_qos());
  const auto field = field_sub->take();
  ASSERT_TRUE(field.has_value());
  const msg::Provenance& fp = field->provenance;
  EXPECT_EQ(fp.learner_version, DVPF_EXPECTED_LEARNER_VERSION);
  EXPECT_EQ(fp.job, "learn reward");
  EXPECT_EQ(fp.request, (msg::Correlation{"test", 2}));
  ASSERT_EQ(fp.demonstrations.size(), 1u);
  EXPECT_EQ(fp.demonstrations[0].digest, digest);
  EXPECT_EQ(fp.demonstrations[0].steps, mp.demonstrations[0].steps);
  EXPECT_EQ(field->limits, (msg::VehicleLimits{1.5, 0.75, 2.0, 0.0}));
  // Beside the policy file, and persisted.
  EXPECT_EQ(msg_codec::provenance_from_text(io::read_file(r.result_path + ".provenance"), "p"), fp);
  EXPECT_TRUE(std::filesystem::is_regular_file(dir_ / "state" / "last_policy.dvpf.provenance"));

  // A plan request of that policy file publishes the field with the same provenance.
  msg::LearnerRequest plan = request(msg::LearnerRequestKind::kPlan, {{"policy", r.result_path}});
  plan.demonstration_files.clear();  // publish only (no Table 2)
  const msg::LearnerReply p = service_->handle(plan);
  ASSERT_TRUE(p.success) << p.error_message;
  const auto planned = field_sub->take();
  ASSERT_TRUE(planned.has_value());
  EXPECT_EQ(planned->version, field->version + 1);
  EXPECT_EQ(planned->provenance, fp);
  service_.reset();
  model_sub.reset();
  field_sub.reset();
  progress_sub_.reset();

  // A restarted service republishes both with their provenance.
  participant_ = transport::make_inprocess_participant(kDomain + 4);
  service_ = std::make_unique<LearnerService>(persistent, *participant_);
  model_sub = participant_->create_subscriber<msg::TransitionModel>(topics::kTransitionModel,
                                                                    topics::model_qos());
  field_sub =
      participant_->create_subscriber<msg::PolicyField>(topics::kPolicyField, topics::model_qos());
  const auto restored_model = model_sub->take();
  const auto restored_field = field_sub->take();
  ASSERT_TRUE(restored_model.has_value());
  ASSERT_TRUE(restored_field.has_value());
  EXPECT_EQ(restored_model->provenance, mp);
  EXPECT_EQ(restored_field->provenance, fp);
  EXPECT_EQ(restored_field->limits, field->limits);
}

// Tests that the service times a job with the steady clock it was given and stamps its
// messages with the wall clock it was given (no clock read behind the caller's back).
TEST_F(LearnerServiceTest, UsesTheClocksItIsGiven) {
  std::int64_t steady_ns = 5'000'000'000;
  const std::int64_t wall_ns = 1'700'000'000'123'456'789;
  service_.reset();  // one service on the topics at a time
  LearnerService service(
      params_, *participant_, [&] { return wall_ns; }, [&] { return steady_ns += 1'250'000'000; });
  const msg::LearnerReply t = service.handle(request(msg::LearnerRequestKind::kLearnTransition));
  ASSERT_TRUE(t.success) << t.error_message;
  EXPECT_DOUBLE_EQ(metric(t, "seconds"), 1.25);  // one call at the start, one at the end
  EXPECT_EQ(t.header.stamp_ns, wall_ns);
}

// Tests that bad requests get error replies naming the problem and the node keeps serving.
TEST_F(LearnerServiceTest, BadRequestsGetErrorReplies) {
  const auto expect_error = [&](const msg::LearnerRequest& req, std::int32_t code,
                                const char* regex) {
    const msg::LearnerReply r = service_->handle(req);
    EXPECT_FALSE(r.success);
    EXPECT_EQ(r.error_code, code) << r.error_message;
    EXPECT_TRUE(std::regex_search(r.error_message, std::regex(regex)))
        << "got '" << r.error_message << "' for /" << regex << "/";
    EXPECT_EQ(r.correlation.request_id, req.correlation.request_id);
  };
  msg::LearnerRequest unknown = request(msg::LearnerRequestKind::kPlan);
  unknown.kind = 9;
  expect_error(unknown, kBadRequest, "unknown request kind 9");
  expect_error(request(msg::LearnerRequestKind::kLearnReward), kBadRequest,
               "no transition model: give parameter 'transition'");
  expect_error(request(msg::LearnerRequestKind::kPlan), kBadRequest, "no policy");
  expect_error(request(msg::LearnerRequestKind::kLearnTransition, {{"epochs", "many"}}),
               kBadRequest, "parameter 'epochs': expected a number, got 'many'");
  expect_error(request(msg::LearnerRequestKind::kLearnTransition, {{"lattice", "x"}}), kBadRequest,
               "unknown parameter 'lattice'");
  expect_error(request(msg::LearnerRequestKind::kLearnReward, {{"min_speed_mps", "-1"}}),
               kBadRequest, "min_window_speed_mps = -1: must be finite and >= 0");
  msg::LearnerRequest no_demos = request(msg::LearnerRequestKind::kLearnTransition);
  no_demos.demonstration_files.clear();
  expect_error(no_demos, kBadRequest, "needs demonstration_files");
  msg::LearnerRequest missing = request(msg::LearnerRequestKind::kLearnTransition);
  missing.demonstration_files = {"/no/such.csv"};
  expect_error(missing, kBadRequest, "'/no/such.csv' does not exist");
  std::ofstream(dir_ / "bad.csv") << "t,x,y,z,yaw\n0,0,0,0,0\n0.1,0,nan,0,0\n";
  msg::LearnerRequest bad_csv = request(msg::LearnerRequestKind::kLearnTransition);
  bad_csv.demonstration_files = {(dir_ / "bad.csv").string()};
  expect_error(bad_csv, kJobFailed, "bad\\.csv:3:3 \\(y\\): non-finite value 'nan'");
  // A transition model given as the policy, and a corrupt policy file.
  ASSERT_TRUE(service_->handle(request(msg::LearnerRequestKind::kLearnTransition)).success);
  const std::string model = (dir_ / "out" / "transition.dvpf").string();
  expect_error(request(msg::LearnerRequestKind::kPlan, {{"policy", model}}), kJobFailed,
               "expected a DVPF-POLICY file, found 'DVPF-TRANSITION'");
  std::ofstream(dir_ / "junk.dvpf") << "not a policy";
  expect_error(request(msg::LearnerRequestKind::kPlan, {{"policy", (dir_ / "junk.dvpf").string()}}),
               kJobFailed, "junk\\.dvpf: ");
  expect_error(request(msg::LearnerRequestKind::kLearnReward, {{"field", "both"}}), kBadRequest,
               "expected dvpf or vanilla, got 'both'");
  const LearnerServiceStats s = service_->stats();
  EXPECT_EQ(s.succeeded, 1u);
  EXPECT_EQ(s.failed, 12u);
  EXPECT_FALSE(s.busy);
}

// Tests the request / reply path through the transport: a ServiceClient call served by
// serve_one on the node's thread.
TEST_F(LearnerServiceTest, ServesClientsOverTheTransport) {
  std::atomic<bool> stop{false};
  std::thread node([&] {
    while (!stop) service_->serve_one(std::chrono::milliseconds(20));
  });
  transport::ServiceClient<msg::LearnerRequest, msg::LearnerReply> client(*participant_,
                                                                          topics::kLearnerService);
  const auto reply =
      client.call(request(msg::LearnerRequestKind::kLearnTransition), std::chrono::seconds(30));
  ASSERT_TRUE(reply.has_value());
  EXPECT_TRUE(reply->success) << reply->error_message;
  EXPECT_EQ(reply->correlation.client_id, client.client_id());
  msg::LearnerRequest bad = request(msg::LearnerRequestKind::kPlan);
  bad.kind = 0;
  const auto error = client.call(bad, std::chrono::seconds(10));
  ASSERT_TRUE(error.has_value());
  EXPECT_EQ(error->error_code, kBadRequest);
  stop = true;
  node.join();
}

// Tests the parameter file: the shipped defaults parse; unknown keys and bad values are named.
TEST(LearnerServiceParamsTest, ParsesAndRejectsWithKeyNamed) {
  const LearnerServiceParams p = load_learner_service_params(
      std::filesystem::path(DVPF_LEARNER_SOURCE_DIR) / "config/learner_service.yaml");
  EXPECT_EQ(p.common.node_name, "dvpf_learner_service");
  EXPECT_EQ(p.reward.train.epochs, 20);
  EXPECT_EQ(p.publish_field, core::PolicyKind::kDvpf);
  EXPECT_NE(to_yaml(p).find("publish_field: dvpf"), std::string::npos);
  const auto error = [](const std::string& yaml) {
    try {
      parse_learner_service_params(yaml, "p.yaml", ".");
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error("bogus: 1\n").find("bogus"), std::string::npos);
  EXPECT_NE(error("reward: {epochs: -1}\n").find("reward.epochs"), std::string::npos);
  EXPECT_NE(error("publish_field: both\n").find("publish_field"), std::string::npos);
  EXPECT_NE(error("evaluate: {seeds: 0}\n").find("evaluate.seeds"), std::string::npos);
  EXPECT_NE(error("vehicle_limits: {max_speed_xy_mps: -1}\n").find("vehicle_limits"),
            std::string::npos);
  EXPECT_NE(error("vehicle_limits: {top_speed: 1}\n").find("top_speed"), std::string::npos);
  const LearnerServiceParams l = parse_learner_service_params(
      "vehicle_limits: {max_speed_xy_mps: 1.5, max_yaw_rate_radps: 2, from_vehicle: false}\n",
      "p.yaml", ".");
  EXPECT_DOUBLE_EQ(l.reward.vehicle_limits.max_speed_xy_mps, 1.5);
  EXPECT_FALSE(l.limits_from_vehicle);
  EXPECT_TRUE(p.limits_from_vehicle);
  EXPECT_FALSE(p.reward.vehicle_limits.any());
  EXPECT_NE(error("config: /no/such.yaml\n").find("/no/such.yaml"), std::string::npos);
}

}  // namespace
}  // namespace dvpf::learner
