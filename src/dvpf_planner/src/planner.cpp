#include "dvpf/planner/planner.hpp"

#include <cmath>
#include <numeric>
#include <stdexcept>

#include "dvpf/core/action_basis.hpp"
#include "dvpf/msg_codec/conversions.hpp"

namespace dvpf::planner {
namespace {

void require(bool ok, const std::string& field, double value, const char* rule) {
  if (!ok) throw std::invalid_argument(field + " = " + std::to_string(value) + ": must be " + rule);
}

}  // namespace

PlannerMode parse_mode(const std::string& name) {
  if (name == "dvpf") return PlannerMode::kDvpf;
  if (name == "vanilla") return PlannerMode::kVanilla;
  if (name == "expert") return PlannerMode::kExpert;
  throw std::invalid_argument("mode '" + name + "' is not one of dvpf, vanilla, expert");
}

const char* to_string(PlannerMode mode) {
  switch (mode) {
    case PlannerMode::kDvpf:
      return "dvpf";
    case PlannerMode::kVanilla:
      return "vanilla";
    case PlannerMode::kExpert:
      return "expert";
  }
  return "dvpf";
}

void PlannerOptions::validate() const {
  require(std::isfinite(temperature) && temperature > 0.0, "temperature", temperature, "> 0");
  require(std::isfinite(min_direction_l1) && min_direction_l1 >= 0.0, "min_direction_l1",
          min_direction_l1, ">= 0");
  require(std::isfinite(vanilla_scaled_speed), "vanilla_scaled_speed", vanilla_scaled_speed,
          "finite");
  require(std::isfinite(dt_s) && dt_s > 0.0, "dt_s", dt_s, "> 0");
  require(std::isfinite(speed_prior_weight) && speed_prior_weight > 0.0, "speed_prior_weight",
          speed_prior_weight, "> 0");
  require(std::isfinite(fallback_scaled_speed) && fallback_scaled_speed >= 0.0,
          "fallback_scaled_speed", fallback_scaled_speed, ">= 0");
  limits.validate();
  input_gate.validate();
}

Planner::Planner(const PlannerOptions& options)
    : options_(options),
      belief_gate_(options.input_gate),
      pose_gate_(options.input_gate),
      limits_(options.limits) {
  options_.validate();
  if (options_.mode == PlannerMode::kExpert) {
    // Validates the expert options now; the real expert starts with the first input's yaw.
    (void)CircleExpert(options_.expert, 0.0);
  }
}

Planner::~Planner() = default;
Planner::Planner(Planner&&) noexcept = default;
Planner& Planner::operator=(Planner&&) noexcept = default;

void Planner::set_policy_field(const msg_codec::DecodedPolicyField& f) {
  try {
    const core::LatticeSpec& ls = f.lattice;
    const long double cells = static_cast<long double>(ls.x.bins) * ls.y.bins * ls.z.bins *
                              ls.yaw_bins;  // before anything is allocated for it
    if (cells > static_cast<long double>(kMaxFieldCells)) {
      throw std::invalid_argument("policy field lattice of " + std::to_string(ls.x.bins) + " x " +
                                  std::to_string(ls.y.bins) + " x " + std::to_string(ls.z.bins) +
                                  " x " + std::to_string(ls.yaw_bins) +
                                  " cells: above the limit of " + std::to_string(kMaxFieldCells) +
                                  " cells");
    }
    auto lattice = std::make_unique<core::Lattice>(f.lattice);
    // The field's own run-time parameters win over the planner's (they are what it was
    // learned with); a field without them uses the planner's.
    const msg_codec::FieldParameters& fp = f.parameters;
    const double dt_s = fp.dt_s > 0.0 ? fp.dt_s : options_.dt_s;
    const double prior =
        fp.speed_prior_weight > 0.0 ? fp.speed_prior_weight : options_.speed_prior_weight;
    const double temperature = fp.temperature > 0.0 ? fp.temperature : options_.temperature;
    const core::ActionBasis basis(fp.has_scale() ? fp.scale
                                                 : core::ActionScale::from_lattice(*lattice, dt_s));
    core::SpeedModel speed(*lattice, prior);
    if (f.has_speed_model()) {
      const double w = std::accumulate(f.speed_weight.begin(), f.speed_weight.end(), 0.0);
      const double ws = std::accumulate(f.speed_weighted.begin(), f.speed_weighted.end(), 0.0);
      speed = core::SpeedModel::from_parts(*lattice, f.speed_weight, f.speed_weighted,
                                           w > 0.0 ? ws / w : 0.0, prior);
    } else {
      // A constant speed: no local data, global mean = the fallback speed.
      speed = core::SpeedModel::from_parts(*lattice, std::vector<double>(lattice->size(), 0.0),
                                           std::vector<double>(lattice->size(), 0.0),
                                           options_.fallback_scaled_speed, prior);
    }
    core::PolicyOptions po;
    po.temperature = temperature;
    po.min_direction_l1 = options_.min_direction_l1;
    po.vanilla_scaled_speed = options_.vanilla_scaled_speed;
    auto field = std::make_unique<core::VectorPolicyField>(*lattice, basis, f.q, std::move(speed),
                                                           options_.mode == PlannerMode::kVanilla
                                                               ? core::PolicyKind::kVanilla
                                                               : core::PolicyKind::kDvpf,
                                                           po);
    field_ = std::move(field);
    field_lattice_ = std::move(lattice);
    field_version_ = f.version;
    ++counters_.fields_accepted;
  } catch (const std::invalid_argument&) {
    ++counters_.fields_rejected;
    throw;
  }
}

std::optional<core::Velocity4> Planner::expert(std::int64_t t_ns, const core::State4& s) {
  if (!expert_) {
    expert_ = std::make_unique<CircleExpert>(options_.expert, s[3]);
    expert_t0_ns_ = t_ns;
  }
  const double t_s = static_cast<double>(t_ns - *expert_t0_ns_) * 1e-9;
  last_expert_ = expert_->command(t_s, {s[0], s[1], s[2], s[3]});
  const auto& v = last_expert_->velocity;
  ++counters_.decisions;
  return core::Velocity4(v[0], v[1], v[2], v[3]);
}

void Planner::set_vehicle_limits(const core::VehicleLimits& limits) {
  limits.validate();
  limits_ = limits;
}

std::optional<core::Velocity4> Planner::shape(std::int64_t t_ns, std::optional<core::Velocity4> v) {
  if (!v) return v;
  const double dt_s = last_command_ && t_ns > last_command_->first
                          ? static_cast<double>(t_ns - last_command_->first) * 1e-9
                          : 0.0;
  const core::ShapedCommand s = core::shape_to_limits(
      *v, limits_, last_command_ ? last_command_->second : core::Velocity4::Zero(), dt_s);
  if (s.shaped()) {
    ++counters_.commands_shaped;
    counters_.translation_scaled += s.translation_scaled ? 1 : 0;
    counters_.yaw_clamped += s.yaw_clamped ? 1 : 0;
    counters_.accel_limited += s.accel_limited ? 1 : 0;
  }
  last_command_ = std::pair{t_ns, s.velocity};
  return s.velocity;
}

bool Planner::admit(std::int64_t t_ns, const std::optional<msg::LatticeSpec>& lattice) {
  InputGate& gate = lattice ? belief_gate_ : pose_gate_;
  const bool ok = gate.admit(t_ns, lattice);
  counters_.inputs_gated = belief_gate_.counters().refused + pose_gate_.counters().refused;
  counters_.input_switches = belief_gate_.counters().switches + pose_gate_.counters().switches;
  return ok;
}

std::optional<core::Velocity4> Planner::decide_state(std::int64_t t_ns, const core::State4& s) {
  if (!s.allFinite()) {
    ++counters_.bad_inputs;
    return std::nullopt;
  }
  if (!admit(t_ns, std::nullopt)) return std::nullopt;
  return shape(t_ns, decide_raw(t_ns, s));
}

// s is finite (checked by the callers).
std::optional<core::Velocity4> Planner::decide_raw(std::int64_t t_ns, const core::State4& s) {
  if (options_.mode == PlannerMode::kExpert) return expert(t_ns, s);
  if (!field_) {
    ++counters_.waiting_for_field;
    return std::nullopt;
  }
  ++counters_.decisions;
  return field_->command(s);
}

std::optional<core::Velocity4> Planner::decide_belief(std::int64_t t_ns,
                                                      const msg::SparseBelief& b) {
  const core::State4 mean(b.mean_x_m, b.mean_y_m, b.mean_z_m, b.mean_yaw_rad);
  if (!mean.allFinite()) {
    ++counters_.bad_inputs;
    return std::nullopt;
  }
  if (!admit(t_ns, b.lattice)) return std::nullopt;
  if (options_.mode != PlannerMode::kDvpf || !field_) return shape(t_ns, decide_raw(t_ns, mean));
  core::SparseBelief belief;
  try {
    belief = msg_codec::to_core_belief(b, *field_lattice_);
  } catch (const msg_codec::ConversionError&) {
    ++counters_.belief_fallbacks;
    return shape(t_ns, decide_raw(t_ns, mean));
  }
  ++counters_.decisions;
  return shape(t_ns, field_->command(belief));
}

}  // namespace dvpf::planner
