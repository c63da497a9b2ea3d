// The learner service's dispatch and jobs. Its YAML parameters are in service_params.cpp, its
// request parameters in request_params.cpp, the job options of both in job_options.cpp.
#include "dvpf/learner/learner_service.hpp"

#include <cstring>
#include <exception>
#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "dvpf/io/atomic_file.hpp"
#include "dvpf/io/demonstration_csv.hpp"
#include "dvpf/io/io_error.hpp"
#include "dvpf/io/log.hpp"
#include "dvpf/io/model_file.hpp"
#include "dvpf/io/stop_signal.hpp"
#include "dvpf/learner/demo_source.hpp"
#include "dvpf/learner/job_options.hpp"
#include "dvpf/learner/transition_job.hpp"
#include "dvpf/msg_codec/conversions.hpp"
#include "dvpf/msg_codec/policy_field_codec.hpp"
#include "dvpf/msg_codec/provenance.hpp"
#include "dvpf/transport/host.hpp"
#include "dvpf/transport/topics.hpp"
#include "request_params.hpp"

namespace dvpf::learner {
namespace {

// Files of the persisted state (LearnerServiceParams::persist_dir).
constexpr const char* kPersistedModel = "last_transition.dvpf";
constexpr const char* kPersistedPolicy = "last_policy.dvpf";
constexpr const char* kPersistedFieldKind = "last_field.txt";
// Beside a model or policy file: its provenance (msg_codec/provenance.hpp text form).
constexpr const char* kProvenanceSuffix = ".provenance";

#ifndef DVPF_LEARNER_VERSION
#define DVPF_LEARNER_VERSION "unknown"
#endif

std::filesystem::path provenance_path(const std::filesystem::path& model) {
  return model.string() + kProvenanceSuffix;
}

void save_provenance(const std::filesystem::path& model, const msg::Provenance& p) {
  io::write_file_atomic(provenance_path(model), msg_codec::provenance_to_text(p));
}

// The provenance beside `model`, or an empty one (logged) when there is none or it is bad.
msg::Provenance load_provenance(const std::filesystem::path& model) {
  const std::filesystem::path f = provenance_path(model);
  if (!std::filesystem::exists(f)) {
    io::log_warn("learner: ", model.string(), " has no provenance file ", f.string(),
                 ": its field carries no provenance (planners that require one refuse it)");
    return {};
  }
  try {
    return msg_codec::provenance_from_text(io::read_file(f, 1 << 20), f.string());
  } catch (const std::exception& e) {
    io::log_error("learner: provenance not read: ", e.what());
    return {};
  }
}

// The digest of a demonstration: of the CSV file's bytes; of a bag folder, of the steps read
// from it (state and action doubles, in order).
msg::DemonstrationRef demonstration_ref(const std::string& spec, const core::Demonstration& d) {
  msg::DemonstrationRef r;
  const DemoSource src = parse_demo_source(spec);
  r.name = src.path.filename().string();
  if (r.name.empty()) r.name = src.path.parent_path().filename().string();
  r.steps = d.steps();
  std::uint64_t h = 0;
  if (!src.bag) {
    h = msg_codec::fnv1a64(io::read_file(src.path));
  } else {
    h = msg_codec::fnv1a64(spec);
    const auto add = [&h](const auto& v) {
      for (Eigen::Index i = 0; i < v.size(); ++i) {
        const double x = v[i];
        char b[sizeof x];
        std::memcpy(b, &x, sizeof x);
        h = msg_codec::fnv1a64(std::string_view(b, sizeof b), h);
      }
    };
    for (const core::State4& s : d.state) add(s);
    for (const core::Velocity4& a : d.action) add(a);
  }
  r.digest = msg_codec::fnv1a64_digest(h);
  return r;
}

core::PolicyKind parse_kind(const std::string& v, const std::string& what) {
  if (v == "dvpf") return core::PolicyKind::kDvpf;
  if (v == "vanilla") return core::PolicyKind::kVanilla;
  throw BadRequest(what + ": expected dvpf or vanilla, got '" + v + "'");
}

void add(msg::LearnerReply& r, const std::string& name, double value) {
  r.metrics.push_back({name, value});
}

}  // namespace

struct LearnerService::Job {
  const msg::LearnerRequest& request;
  std::filesystem::path output_dir;
  std::int64_t start_steady_ns = 0;

  /// Also records each demonstration (name, steps, digest) in `demonstrations`.
  std::vector<core::Demonstration> load_demos(double dt_s, io::CommandSampling sampling) {
    std::vector<core::Demonstration> demos;
    demonstrations.clear();
    for (const std::string& f : request.demonstration_files) {
      // A CSV file or a bag folder (BAG[:POSE_TOPIC[,COMMAND_TOPIC]]) on this host.
      if (!demo_source_exists(f)) {
        throw BadRequest("demonstration file '" + f + "' does not exist");
      }
      demos.push_back(load_demonstration(f, {dt_s, sampling}));
      demonstrations.push_back(demonstration_ref(f, demos.back()));
    }
    return demos;
  }
  /// Who made a model in this job, from the demonstrations loaded last.
  msg::Provenance provenance(const std::string& job, std::int64_t now_ns) const {
    msg::Provenance p;
    p.learner_version = DVPF_LEARNER_VERSION;
    p.created_ns = now_ns;
    p.host = transport::host_name();
    p.job = job;
    p.request = request.correlation;
    p.demonstrations = demonstrations;
    return p;
  }
  std::vector<msg::DemonstrationRef> demonstrations;
  void require_demos() const {
    if (request.demonstration_files.empty()) {
      throw BadRequest("this request needs demonstration_files");
    }
  }
  std::filesystem::path out(const char* name) {
    std::filesystem::create_directories(output_dir);
    return output_dir / name;
  }
};

LearnerService::LearnerService(LearnerServiceParams params, transport::Participant& participant,
                               std::function<std::int64_t()> wall_now_ns,
                               std::function<std::int64_t()> steady_now_ns)
    : params_(std::move(params)),
      wall_now_ns_(std::move(wall_now_ns)),
      steady_now_ns_(std::move(steady_now_ns)) {
  server_ = std::make_unique<transport::ServiceServer<msg::LearnerRequest, msg::LearnerReply>>(
      participant, topics::kLearnerService);
  progress_pub_ = participant.create_publisher<msg::LearnerProgress>(
      transport::progress_topic(topics::kLearnerService), topics::learner_progress_qos());
  model_pub_ = participant.create_publisher<msg::TransitionModel>(topics::kTransitionModel,
                                                                  topics::model_qos());
  field_pub_ =
      participant.create_publisher<msg::PolicyField>(topics::kPolicyField, topics::model_qos());
  if (params_.limits_from_vehicle) {
    transport::SubscriberOptions<msg::VehicleStatus> so;
    so.on_message = [this](const msg::VehicleStatus& m) {
      const core::VehicleLimits l{m.max_speed_xy_mps, m.max_speed_z_mps, m.max_yaw_rate_radps,
                                  m.max_accel_mps2};
      if (!l.any()) return;
      std::lock_guard lock(mutex_);
      if (l == stats_.vehicle_limits) return;
      stats_.vehicle_limits = l;
      io::log_info("vehicle limits from ", topics::kVehicleStatus, ": xy ", l.max_speed_xy_mps,
                   " m/s, z ", l.max_speed_z_mps, " m/s, yaw rate ", l.max_yaw_rate_radps,
                   " rad/s (the reward job's speed model stays within them)");
    };
    status_sub_ = participant.create_subscriber<msg::VehicleStatus>(topics::kVehicleStatus,
                                                                    topics::status_qos(), so);
  }
  restore_persisted();
}

LearnerService::~LearnerService() { status_sub_.reset(); }

LearnerServiceStats LearnerService::stats() const {
  std::lock_guard lock(mutex_);
  LearnerServiceStats s = stats_;
  s.invalid_requests = server_->request_stats().rejected;
  return s;
}

void LearnerService::set_stage(const std::string& stage) {
  std::lock_guard lock(mutex_);
  stats_.stage = stage;
}

void LearnerService::progress(const msg::Correlation& c, float fraction, const std::string& stage,
                              std::uint32_t iteration, double loss) {
  if (io::stop_requested()) throw io::StopRequested{io::stop_signal()};
  msg::LearnerProgress p;
  p.correlation = c;
  p.header.stamp_ns = wall_now_ns_();
  p.header.frame_id = params_.common.frame_id;
  p.fraction = fraction;
  p.stage = stage;
  p.iteration = iteration;
  p.loss = std::isfinite(loss) ? loss : 0.0;
  progress_pub_->publish(p);
  std::lock_guard lock(mutex_);
  ++stats_.progress_published;
  stats_.stage = stage;
}

bool LearnerService::serve_one(transport::Duration timeout) {
  const std::optional<msg::LearnerRequest> r = server_->wait_request(timeout);
  if (!r) return false;
  msg::LearnerReply reply = handle(*r);
  if (!server_->reply(*r, std::move(reply))) io::log_warn("learner: could not publish a reply");
  return true;
}

msg::LearnerReply LearnerService::handle(const msg::LearnerRequest& request) {
  {
    std::lock_guard lock(mutex_);
    ++stats_.requests;
    stats_.busy = true;
  }
  msg::LearnerReply reply;
  reply.correlation = request.correlation;
  Job job{
      request,
      request.output_dir.empty() ? params_.output_dir : std::filesystem::path(request.output_dir),
      steady_now_ns_(),
      {}};
  io::log_info("learner: request ", request.correlation.client_id, "#",
               request.correlation.request_id, " kind ", static_cast<int>(request.kind), " with ",
               request.demonstration_files.size(), " demonstration files");
  try {
    switch (static_cast<msg::LearnerRequestKind>(request.kind)) {
      case msg::LearnerRequestKind::kLearnTransition:
        reply = learn_transition(job);
        break;
      case msg::LearnerRequestKind::kLearnReward:
        reply = learn_reward(job);
        break;
      case msg::LearnerRequestKind::kPlan:
        reply = plan(job);
        break;
      default:
        throw BadRequest("unknown request kind " + std::to_string(request.kind) +
                         " (1 learn transition, 2 learn reward, 3 plan)");
    }
    reply.success = true;
    add(reply, "seconds", 1e-9 * static_cast<double>(steady_now_ns_() - job.start_steady_ns));
  } catch (const BadRequest& e) {
    reply = {};
    reply.error_code = kBadRequest;
    reply.error_message = std::string("bad request: ") + e.what();
  } catch (const io::StopRequested& s) {
    reply = {};
    reply.error_code = kInterrupted;
    reply.error_message = "interrupted by signal " + std::to_string(s.signal);
  } catch (const std::exception& e) {
    reply = {};
    reply.error_code = kJobFailed;
    reply.error_message = e.what();
  } catch (...) {
    reply = {};
    reply.error_code = kJobFailed;
    reply.error_message = "unknown error";
  }
  reply.correlation = request.correlation;
  reply.header.stamp_ns = wall_now_ns_();
  reply.header.frame_id = params_.common.frame_id;
  std::lock_guard lock(mutex_);
  stats_.busy = false;
  if (reply.success) {
    ++stats_.succeeded;
    io::log_info("learner: request ", request.correlation.request_id, " done: ", reply.result_path);
  } else {
    ++stats_.failed;
    stats_.last_error = reply.error_message;
    io::log_warn("learner: request ", request.correlation.request_id,
                 " failed: ", reply.error_message);
  }
  return reply;
}

msg::LearnerReply LearnerService::learn_transition(Job& job) {
  const RequestParams rp(job.request.parameters, request_keys({"config"}, transition_options()));
  io::DvpfConfig config = params_.config;
  if (const std::string* c = rp.find("config")) {
    if (!std::filesystem::is_regular_file(*c))
      throw BadRequest("config '" + *c + "' does not exist");
    config = io::load_config(*c);
  }
  read_request_options(rp, transition_options(), &config);
  if (config.training.speed_scaled) {
    throw BadRequest(
        "config training.speed_scaled: the TransitionModel message does not carry speed-scaled "
        "kernels yet (the tracker would misuse them); learn them with dvpf_learn transition");
  }
  job.require_demos();
  set_stage("transition");
  const std::vector<core::Demonstration> demos =
      job.load_demos(config.dt_s, config.command_sampling);
  const auto epochs = static_cast<float>(std::max(1, config.training.epochs));
  const TransitionJobResult r =
      learn_transitions(demos, config, [&](const core::TransitionEpochReport& e) {
        progress(job.request.correlation, static_cast<float>(e.epoch) / epochs, "transition",
                 static_cast<std::uint32_t>(e.epoch), e.mean_loss);
      });
  const std::filesystem::path model_path = job.out("transition.dvpf");
  io::save_dynamics_model(model_path, r.model);
  std::ostringstream json;
  write_metrics_json(json, r, config);
  io::write_file_atomic(job.out("transition.json"), json.str());
  last_model_ = r.model;
  last_model_provenance_ = job.provenance("learn transition", wall_now_ns_());
  save_provenance(model_path, last_model_provenance_);
  publish_model(r.model);
  msg::LearnerReply reply;
  reply.result_path = model_path.string();
  if (r.table1.samples > 0) add(reply, "table1_all", r.table1.all);
  for (std::size_t a = 0; a < core::kNumActions; ++a) {
    if (r.table1.count[a] > 0) {
      add(reply, "table1_" + std::string(core::kActionNames[a]), r.table1.cosine[a]);
    }
  }
  add(reply, "training_samples", static_cast<double>(r.training_samples));
  add(reply, "final_loss", std::isfinite(r.final_loss) ? r.final_loss : 0.0);
  add(reply, "model_version", static_cast<double>(model_version_));
  return reply;
}

msg::LearnerReply LearnerService::learn_reward(Job& job) {
  const RequestParams rp(job.request.parameters,
                         request_keys(request_keys({"transition", "field"}, reward_options()),
                                      vehicle_limit_options()));
  RewardJobOptions options = params_.reward;
  bool limits_from_vehicle = false;
  {
    std::lock_guard lock(mutex_);
    if (stats_.vehicle_limits.any()) {
      options.vehicle_limits = stats_.vehicle_limits;
      limits_from_vehicle = true;
    }
  }
  {
    core::VehicleLimits& l = options.vehicle_limits;
    const core::VehicleLimits before = l;
    read_request_options(rp, vehicle_limit_options(), &options);
    if (!(l == before)) limits_from_vehicle = false;
    try {
      l.validate();
    } catch (const std::invalid_argument& e) {
      throw BadRequest(std::string("vehicle limit parameters: ") + e.what());
    }
  }
  read_request_options(rp, reward_options(), &options);
  try {
    options.train.steps.validate();
  } catch (const std::invalid_argument& e) {
    throw BadRequest(std::string("parameters min_speed_mps / min_altitude_m: ") + e.what());
  }
  core::PolicyKind field = params_.publish_field;
  if (const std::string* f = rp.find("field")) field = parse_kind(*f, "parameter 'field'");
  core::DynamicsModel model;
  if (const std::string* t = rp.find("transition")) {
    if (!std::filesystem::is_regular_file(*t)) {
      throw BadRequest("transition model '" + *t + "' does not exist");
    }
    model = io::load_dynamics_model(*t);
  } else if (last_model_) {
    model = *last_model_;
  } else {
    throw BadRequest("no transition model: give parameter 'transition' or learn one first");
  }
  job.require_demos();
  set_stage("reward dvpf");
  const std::vector<core::Demonstration> demos =
      job.load_demos(model.dt_s, params_.config.command_sampling);
  const float total = 2.0F * static_cast<float>(std::max(1, options.train.epochs));
  const RewardJobResult r = learn_rewards(
      demos, model, options, [&](core::PolicyKind kind, const core::RewardEpochReport& e) {
        const bool dvpf = kind == core::PolicyKind::kDvpf;
        const float done = static_cast<float>(e.epoch + (dvpf ? 0 : options.train.epochs));
        progress(job.request.correlation, done / total, dvpf ? "reward dvpf" : "reward vanilla",
                 static_cast<std::uint32_t>(e.epoch), e.mean_loss);
      });
  const std::filesystem::path policy_path = job.out("policy.dvpf");
  io::save_policy(policy_path, r.policy);
  std::ostringstream json;
  write_reward_metrics_json(json, r, options);
  io::write_file_atomic(job.out("reward.json"), json.str());
  last_policy_ = r.policy;
  last_policy_provenance_ = job.provenance("learn reward", wall_now_ns_());
  save_provenance(policy_path, last_policy_provenance_);
  publish_field(r.policy, field);
  msg::LearnerReply reply;
  reply.result_path = policy_path.string();
  add(reply, "dvpf_final_loss", r.dvpf_final_loss);
  add(reply, "vanilla_final_loss", r.vanilla_final_loss);
  add(reply, "samples", static_cast<double>(r.dvpf_samples));
  add(reply, "field_version", static_cast<double>(field_version_));
  const core::VehicleLimits& vl = options.vehicle_limits;
  add(reply, "limit_xy_mps", vl.max_speed_xy_mps);
  add(reply, "limit_z_mps", vl.max_speed_z_mps);
  add(reply, "limit_yaw_rate_radps", vl.max_yaw_rate_radps);
  add(reply, "limits_from_vehicle", limits_from_vehicle ? 1.0 : 0.0);
  add(reply, "demo_steps_over_limits", static_cast<double>(r.limits.over_limits));
  add(reply, "demo_fraction_over_limits", r.limits.fraction_over());
  add(reply, "demo_max_xy_mps", r.limits.max_xy_mps);
  add(reply, "demo_max_yaw_rate_radps", r.limits.max_yaw_rate_radps);
  io::log_info("reward: speed model within the vehicle limits xy ", vl.max_speed_xy_mps, " m/s, z ",
               vl.max_speed_z_mps, " m/s, yaw rate ", vl.max_yaw_rate_radps, " rad/s (",
               limits_from_vehicle ? "advertised by the vehicle" : "configured / requested",
               "; 0: none): ", r.limits.over_limits, " of ", r.limits.steps,
               " demonstrated steps exceeded them (", 100.0 * r.limits.fraction_over(),
               " %; max |v_xy| ", r.limits.max_xy_mps, " m/s, max |yaw rate| ",
               r.limits.max_yaw_rate_radps, " rad/s)");
  return reply;
}

msg::LearnerReply LearnerService::plan(Job& job) {
  const RequestParams rp(job.request.parameters,
                         request_keys({"policy", "field"}, evaluate_options()));
  EvaluateJobOptions options = params_.evaluate;
  read_request_options(rp, evaluate_options(), &options);
  core::PolicyKind field = params_.publish_field;
  if (const std::string* f = rp.find("field")) field = parse_kind(*f, "parameter 'field'");
  std::string policy_path;
  if (const std::string* p = rp.find("policy")) {
    if (!std::filesystem::is_regular_file(*p))
      throw BadRequest("policy '" + *p + "' does not exist");
    last_policy_ = io::load_policy(*p);
    last_policy_provenance_ = load_provenance(*p);
    policy_path = *p;
  } else if (!last_policy_) {
    throw BadRequest("no policy: give parameter 'policy' or learn a reward first");
  }
  const io::PolicyBundle& policy = *last_policy_;
  publish_field(policy, field);
  msg::LearnerReply reply;
  reply.result_path = policy_path;
  add(reply, "field_version", static_cast<double>(field_version_));
  if (job.request.demonstration_files.empty()) return reply;
  set_stage("evaluate");
  const std::vector<core::Demonstration> demos =
      job.load_demos(policy.dynamics.dt_s, params_.config.command_sampling);
  progress(job.request.correlation, 0.0F, "evaluate", 0, 0.0);
  const core::Table2 t = evaluate_table2(policy, demos, options);
  progress(job.request.correlation, 1.0F, "evaluate", 1, 0.0);
  std::ostringstream json;
  write_table2_json(json, t, demos.size(), options, demos);
  const std::filesystem::path table_path = job.out("table2.json");
  io::write_file_atomic(table_path, json.str());
  reply.result_path = table_path.string();
  add(reply, "dvpf_deviation", t.dvpf.deviation);
  add(reply, "dvpf_max_accel", t.dvpf.max_accel);
  add(reply, "dvpf_progress", t.dvpf.progress);
  add(reply, "dvpf_symmetric_deviation", t.dvpf.symmetric);
  add(reply, "vanilla_deviation", t.vanilla.deviation);
  add(reply, "vanilla_progress", t.vanilla.progress);
  add(reply, "vanilla_symmetric_deviation", t.vanilla.symmetric);
  add(reply, "vanilla_max_accel", t.vanilla.max_accel);
  add(reply, "rollouts", static_cast<double>(t.dvpf.rollouts));
  return reply;
}

void LearnerService::publish_model(const core::DynamicsModel& model, bool persist) {
  msg::TransitionModel m = msg_codec::to_msg(model, ++model_version_, last_model_provenance_);
  m.header.stamp_ns = wall_now_ns_();
  m.header.frame_id = params_.common.frame_id;
  model_pub_->publish(m);
  {
    std::lock_guard lock(mutex_);
    ++stats_.models_published;
  }
  if (!persist || params_.persist_dir.empty()) return;
  try {
    std::filesystem::create_directories(params_.persist_dir);
    io::save_dynamics_model(params_.persist_dir / kPersistedModel, model);
    save_provenance(params_.persist_dir / kPersistedModel, last_model_provenance_);
  } catch (const std::exception& e) {
    io::log_error("learner: could not persist the transition model in ",
                  params_.persist_dir.string(), ": ", e.what());
  }
}

void LearnerService::restore_persisted() {
  if (params_.persist_dir.empty()) return;
  const std::filesystem::path model = params_.persist_dir / kPersistedModel;
  const std::filesystem::path policy = params_.persist_dir / kPersistedPolicy;
  const std::filesystem::path kind = params_.persist_dir / kPersistedFieldKind;
  if (std::filesystem::exists(model)) {
    try {
      last_model_ = io::load_dynamics_model(model);
      last_model_provenance_ = load_provenance(model);
      publish_model(*last_model_, /*persist=*/false);
      io::log_info("learner: republished the persisted transition model ", model.string());
    } catch (const std::exception& e) {
      last_model_.reset();
      io::log_error("learner: persisted transition model not restored: ", e.what());
    }
  }
  if (std::filesystem::exists(policy)) {
    try {
      io::PolicyBundle bundle = io::load_policy(policy);
      std::string name(policy_kind_name(params_.publish_field));
      if (std::filesystem::exists(kind)) {
        std::istringstream text(io::read_file(kind, 64));
        text >> name;
      }
      const core::PolicyKind k = parse_kind(name, kind.string());
      last_policy_ = std::move(bundle);
      last_policy_provenance_ = load_provenance(policy);
      publish_field(*last_policy_, k, /*persist=*/false);
      io::log_info("learner: republished the persisted ", policy_kind_name(k), " policy field ",
                   policy.string());
    } catch (const std::exception& e) {
      last_policy_.reset();
      io::log_error("learner: persisted policy not restored: ", e.what());
    }
  }
}

void LearnerService::publish_field(const io::PolicyBundle& policy, core::PolicyKind kind,
                                   bool persist) {
  const core::Lattice lattice(policy.dynamics.lattice);
  const core::SpeedModel speed = policy.speed_model();
  msg::Header header;
  header.stamp_ns = wall_now_ns_();
  header.frame_id = params_.common.frame_id;
  msg_codec::FieldParameters fp;
  fp.dt_s = policy.dynamics.dt_s;
  fp.temperature = policy.options.temperature;
  fp.speed_prior_weight = policy.speed.prior_weight;
  fp.scale = policy.dynamics.scale;
  fp.limits = policy.options.limits;
  const msg::PolicyField m =
      msg_codec::encode_policy_field(lattice, policy.tables(kind).q, &speed, ++field_version_,
                                     header, fp, last_policy_provenance_);
  field_pub_->publish(m);
  {
    std::lock_guard lock(mutex_);
    ++stats_.fields_published;
  }
  io::log_info("learner: published the ", policy_kind_name(kind), " policy field version ",
               field_version_, " (", lattice.describe(), ", dt ", fp.dt_s, " s, temperature ",
               fp.temperature, ", speed prior weight ", fp.speed_prior_weight,
               "; provenance: ", msg_codec::describe(m.provenance), ")");
  if (!persist || params_.persist_dir.empty()) return;
  try {
    std::filesystem::create_directories(params_.persist_dir);
    io::save_policy(params_.persist_dir / kPersistedPolicy, policy);
    save_provenance(params_.persist_dir / kPersistedPolicy, last_policy_provenance_);
    io::write_file_atomic(params_.persist_dir / kPersistedFieldKind,
                          std::string(policy_kind_name(kind)) + "\n");
  } catch (const std::exception& e) {
    io::log_error("learner: could not persist the policy in ", params_.persist_dir.string(), ": ",
                  e.what());
  }
}

}  // namespace dvpf::learner
