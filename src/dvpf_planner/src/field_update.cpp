#include "dvpf/planner/field_update.hpp"

#include <sstream>
#include <stdexcept>

namespace dvpf::planner {

FieldUpdate parse_field_update(const std::string& name) {
  if (name == "immediate") return FieldUpdate::kImmediate;
  if (name == "safe_moment") return FieldUpdate::kSafeMoment;
  if (name == "operator") return FieldUpdate::kOperator;
  throw std::invalid_argument("field_update '" + name +
                              "' is not immediate, safe_moment or operator");
}

const char* to_string(FieldUpdate u) {
  switch (u) {
    case FieldUpdate::kImmediate:
      return "immediate";
    case FieldUpdate::kSafeMoment:
      return "safe_moment";
    case FieldUpdate::kOperator:
      return "operator";
  }
  return "immediate";
}

namespace {

std::string describe(const core::LatticeSpec& s) {
  std::ostringstream o;
  o << "x [" << s.x.min_m << ", " << s.x.max_m << "] m x " << s.x.bins << ", y [" << s.y.min_m
    << ", " << s.y.max_m << "] m x " << s.y.bins << ", z [" << s.z.min_m << ", " << s.z.max_m
    << "] m x " << s.z.bins << ", yaw x " << s.yaw_bins;
  return o.str();
}

// Empty when the field's limit `f` fits the flying limit `v` (0: none).
std::string limit_problem(const char* name, double f, double v, bool require) {
  if (!(v > 0.0)) return {};
  std::ostringstream o;
  if (!(f > 0.0)) {
    if (!require) return {};
    o << "the field carries no " << name << " but the planner flies with " << v
      << " (field_check.require_limits)";
    return o.str();
  }
  if (f > v * (1.0 + 1e-9)) {
    o << "the field's " << name << " " << f << " is above the planner's " << v;
    return o.str();
  }
  return {};
}

}  // namespace

FieldCheck check_field(const msg_codec::DecodedPolicyField& field, const FieldCheckOptions& options,
                       const core::VehicleLimits& flying) {
  if (options.lattice && !(field.lattice == *options.lattice)) {
    return {"lattice", "the field's lattice (" + describe(field.lattice) +
                           ") is not the planner's field_check.lattice (" +
                           describe(*options.lattice) + ")"};
  }
  const core::VehicleLimits& f = field.parameters.limits;
  const bool req = options.require_limits;
  for (const std::string& p :
       {limit_problem("max_speed_xy_mps", f.max_speed_xy_mps, flying.max_speed_xy_mps, req),
        limit_problem("max_speed_z_mps", f.max_speed_z_mps, flying.max_speed_z_mps, req),
        limit_problem("max_yaw_rate_radps", f.max_yaw_rate_radps, flying.max_yaw_rate_radps, req),
        limit_problem("max_accel_mps2", f.max_accel_mps2, flying.max_accel_mps2, req)}) {
    if (!p.empty()) return {"limits", p};
  }
  if (options.require_provenance) {
    const msg::Provenance& p = field.provenance;
    if (p.learner_version.empty()) {
      return {"provenance", "no learner version (who learned this field is unknown)"};
    }
    if (p.demonstrations.empty()) {
      return {"provenance", "no demonstrations (what this field was learned from is unknown)"};
    }
    for (std::size_t i = 0; i < p.demonstrations.size(); ++i) {
      const msg::DemonstrationRef& d = p.demonstrations[i];
      if (d.name.empty() || d.steps == 0 || d.digest.empty()) {
        return {"provenance", "demonstration " + std::to_string(i) + " ('" + d.name +
                                  "') has no name, no steps or no digest"};
      }
    }
  }
  return {};
}

bool safe_mode_for_update(std::uint8_t vehicle_mode) {
  switch (static_cast<msg::VehicleMode>(vehicle_mode)) {
    case msg::VehicleMode::kIdle:
    case msg::VehicleMode::kArmed:
    case msg::VehicleMode::kHold:
    case msg::VehicleMode::kLanded:
      return true;
    default:
      return false;
  }
}

}  // namespace dvpf::planner
