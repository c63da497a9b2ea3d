#include "dvpf/io/policy_file.hpp"

#include <array>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "dvpf/core/action_basis.hpp"
#include "dvpf/core/lattice.hpp"
#include "dvpf/io/atomic_file.hpp"
#include "dvpf/io/io_error.hpp"
#include "dvpf/io/model_file.hpp"
#include "dvpf/io/section_file.hpp"

namespace dvpf::io {
namespace {

constexpr std::uint64_t kActions = core::kNumActions;

struct TableNames {
  const char* reward;
  const char* q;
  const char* value;
};
constexpr TableNames kDvpfNames{"dvpf_R", "dvpf_Q", "dvpf_V"};
constexpr TableNames kVanillaNames{"vanilla_R", "vanilla_Q", "vanilla_V"};

void check_table(const std::vector<float>& v, std::size_t expected, const std::string& what) {
  if (v.size() != expected) {
    throw std::invalid_argument("policy " + what + " has " + std::to_string(v.size()) +
                                " values, the lattice needs " + std::to_string(expected));
  }
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i])) {
      throw std::invalid_argument("policy " + what + " holds a non-finite value at index " +
                                  std::to_string(i));
    }
  }
}

void check_options(const core::PolicyOptions& o, double gamma) {
  if (!(gamma >= 0.0 && gamma < 1.0)) {
    throw std::invalid_argument("policy gamma " + std::to_string(gamma) + " outside [0, 1)");
  }
  if (!(o.temperature > 0.0) || !std::isfinite(o.temperature)) {
    throw std::invalid_argument("policy temperature must be finite and > 0, got " +
                                std::to_string(o.temperature));
  }
  if (!(o.min_direction_l1 >= 0.0) || !std::isfinite(o.min_direction_l1)) {
    throw std::invalid_argument("policy min_direction_l1 must be finite and >= 0, got " +
                                std::to_string(o.min_direction_l1));
  }
  if (!std::isfinite(o.vanilla_scaled_speed)) {
    throw std::invalid_argument("policy vanilla_scaled_speed is not finite");
  }
  o.limits.validate();
}

double flag_value(double v, const char* name, const std::string& source) {
  if (v != 0.0 && v != 1.0) {
    throw IoError({source}, std::string("section 'policy_options': ") + name +
                                " must be 0 or 1, got " + std::to_string(v));
  }
  return v;
}

PolicyTables read_tables(const SectionFile& f, const TableNames& names, std::uint64_t n) {
  PolicyTables t;
  t.reward = f.require(names.reward, DType::kF32, {kActions, n}).f32;
  t.q = f.require(names.q, DType::kF32, {kActions, n}).f32;
  t.value = f.require(names.value, DType::kF32, {n}).f32;
  return t;
}

// The lattice size, with a message that names the lattice when a table does not fit it.
void check_table_shapes(const SectionFile& f, const core::LatticeSpec& spec, std::uint64_t n) {
  for (const TableNames* names : {&kDvpfNames, &kVanillaNames}) {
    for (const char* name : {names->reward, names->q, names->value}) {
      const Section* s = f.find(name);
      if (s == nullptr) continue;  // require() reports it
      const bool per_action = name != names->value;
      const std::uint64_t expected = per_action ? kActions * n : n;
      if (s->count() != expected) {
        std::ostringstream msg;
        msg << "section '" << name << "' has " << s->count() << " values but the policy's lattice "
            << lattice_shape(spec) << " (" << n << " cells) needs " << expected
            << ": the tables were learned on another lattice";
        throw IoError({f.source()}, msg.str());
      }
    }
  }
}

}  // namespace

std::string lattice_shape(const core::LatticeSpec& s) {
  return std::to_string(s.x.bins) + "x" + std::to_string(s.y.bins) + "x" +
         std::to_string(s.z.bins) + "x" + std::to_string(s.yaw_bins);
}

SpeedModelParts SpeedModelParts::from(const core::SpeedModel& m) {
  return {m.weight(), m.weighted_speed(), m.global_mean(), m.prior_weight()};
}

core::SpeedModel PolicyBundle::speed_model() const {
  return core::SpeedModel::from_parts(core::Lattice(dynamics.lattice), speed.weight,
                                      speed.weighted_speed, speed.global_mean, speed.prior_weight);
}

core::VectorPolicyField PolicyBundle::field(core::PolicyKind kind) const {
  const core::Lattice lattice(dynamics.lattice);
  return core::VectorPolicyField(lattice, core::ActionBasis(dynamics.scale), tables(kind).q,
                                 speed_model(), kind, options);
}

void PolicyBundle::validate() const {
  const core::Lattice lattice(dynamics.lattice);  // throws on a bad spec
  if (!(dynamics.dt_s > 0.0) || !std::isfinite(dynamics.dt_s)) {
    throw std::invalid_argument("policy dt_s must be finite and > 0, got " +
                                std::to_string(dynamics.dt_s));
  }
  core::ActionBasis check_scale(dynamics.scale);
  check_options(options, gamma);
  const std::size_t n = lattice.size();
  check_table(dvpf.reward, kActions * n, "dvpf R");
  check_table(dvpf.q, kActions * n, "dvpf Q");
  check_table(dvpf.value, n, "dvpf V");
  check_table(vanilla.reward, kActions * n, "vanilla R");
  check_table(vanilla.q, kActions * n, "vanilla Q");
  check_table(vanilla.value, n, "vanilla V");
  speed_model();  // throws on sizes or bad entries
}

std::string encode_policy(const PolicyBundle& b) {
  b.validate();
  const core::Lattice lattice(b.dynamics.lattice);
  const std::uint64_t n = lattice.size();
  SectionFileWriter w(std::string(kPolicyMagic), kPolicyVersion);
  add_lattice_sections(w, b.dynamics.lattice);
  const std::array<double, 1> dt = {b.dynamics.dt_s};
  w.add_f64("dt_s", {1}, dt);
  const core::ActionScale& s = b.dynamics.scale;
  const std::array<double, 4> scale = {s.vx_mps, s.vy_mps, s.vz_mps, s.yaw_rate_radps};
  w.add_f64("action_scale", {4}, scale);
  std::vector<double> logits;
  logits.reserve(kActions * core::kKernelTaps);
  for (int j = 0; j < core::kNumActions; ++j) {
    const core::Kernel& l = b.dynamics.transition.logits(j);
    logits.insert(logits.end(), l.begin(), l.end());
  }
  w.add_f64("logits", {kActions, core::kKernelTaps}, logits);
  if (b.dynamics.speed_scaled) {  // optional, as in DVPF-TRANSITION
    const std::array<std::int64_t, 1> flag = {1};
    w.add_i64("speed_scaled", {1}, flag);
  }
  const std::array<double, 1> gamma = {b.gamma};
  w.add_f64("gamma", {1}, gamma);
  const core::PolicyOptions& o = b.options;
  const std::array<double, 5> options = {o.temperature, o.min_direction_l1,
                                         o.normalise_direction ? 1.0 : 0.0, o.vanilla_scaled_speed,
                                         o.vanilla_nearest_cell ? 1.0 : 0.0};
  w.add_f64("policy_options", {5}, options);
  if (o.limits.any()) {  // optional: a field without limits writes the same file as before
    const core::VehicleLimits& l = o.limits;
    const std::array<double, 4> limits = {l.max_speed_xy_mps, l.max_speed_z_mps,
                                          l.max_yaw_rate_radps, l.max_accel_mps2};
    w.add_f64("vehicle_limits", {4}, limits);
  }
  const std::array<double, 2> speed = {b.speed.global_mean, b.speed.prior_weight};
  w.add_f64("speed_model", {2}, speed);
  w.add_f64("speed_weight", {n}, b.speed.weight);
  w.add_f64("speed_weighted", {n}, b.speed.weighted_speed);
  for (const auto& [names, t] : {std::pair{&kDvpfNames, &b.dvpf}, {&kVanillaNames, &b.vanilla}}) {
    w.add_f32(names->reward, {kActions, n}, t->reward);
    w.add_f32(names->q, {kActions, n}, t->q);
    w.add_f32(names->value, {n}, t->value);
  }
  return w.bytes();
}

PolicyBundle decode_policy(std::string_view bytes, const std::string& source) {
  static constexpr std::array<std::uint32_t, 1> kVersions = {kPolicyVersion};
  const SectionFile f = SectionFile::parse(bytes, source, kPolicyMagic, kVersions);
  PolicyBundle b;
  // The transition part is the DVPF-TRANSITION schema: re-encode those sections as such a
  // file and reuse its decoder, so both formats validate the same way.
  {
    SectionFileWriter t(std::string(kTransitionMagic), kTransitionVersion);
    for (const char* name :
         {"lattice_bounds", "lattice_bins", "dt_s", "action_scale", "logits", "speed_scaled"}) {
      const Section* s = f.find(name);
      if (s == nullptr && std::string_view(name) == "speed_scaled") continue;  // optional
      if (s == nullptr) throw IoError({source}, std::string("missing section '") + name + "'");
      switch (s->dtype) {
        case DType::kF64:
          t.add_f64(s->name, s->dims, s->f64);
          break;
        case DType::kF32:
          t.add_f32(s->name, s->dims, s->f32);
          break;
        case DType::kI64:
          t.add_i64(s->name, s->dims, s->i64);
          break;
      }
    }
    b.dynamics = decode_dynamics_model(t.bytes(), source);
  }
  const core::Lattice lattice(b.dynamics.lattice);
  const std::uint64_t n = lattice.size();
  check_table_shapes(f, b.dynamics.lattice, n);
  b.gamma = f.require("gamma", DType::kF64, {1}).f64[0];
  const std::vector<double>& o = f.require("policy_options", DType::kF64, {5}).f64;
  b.options.temperature = o[0];
  b.options.min_direction_l1 = o[1];
  b.options.normalise_direction = flag_value(o[2], "normalise_direction", source) != 0.0;
  b.options.vanilla_scaled_speed = o[3];
  b.options.vanilla_nearest_cell = flag_value(o[4], "vanilla_nearest_cell", source) != 0.0;
  if (f.find("vehicle_limits") != nullptr) {
    const std::vector<double>& l = f.require("vehicle_limits", DType::kF64, {4}).f64;
    b.options.limits = {l[0], l[1], l[2], l[3]};
    try {
      b.options.limits.validate();
    } catch (const std::invalid_argument& e) {
      throw IoError({source}, std::string("section 'vehicle_limits': ") + e.what());
    }
  }
  try {
    check_options(b.options, b.gamma);
  } catch (const std::invalid_argument& e) {
    throw IoError({source}, e.what());
  }
  const std::vector<double>& sp = f.require("speed_model", DType::kF64, {2}).f64;
  b.speed.global_mean = sp[0];
  b.speed.prior_weight = sp[1];
  for (const char* name : {"speed_weight", "speed_weighted"}) {
    const Section* s = f.find(name);
    if (s != nullptr && s->count() != n) {
      throw IoError({source}, std::string("section '") + name + "' has " +
                                  std::to_string(s->count()) + " values but the policy's lattice " +
                                  lattice_shape(b.dynamics.lattice) + " has " + std::to_string(n) +
                                  " cells");
    }
  }
  b.speed.weight = f.require("speed_weight", DType::kF64, {n}).f64;
  b.speed.weighted_speed = f.require("speed_weighted", DType::kF64, {n}).f64;
  try {
    b.speed_model();
  } catch (const std::invalid_argument& e) {
    throw IoError({source}, std::string("speed model: ") + e.what());
  }
  b.dvpf = read_tables(f, kDvpfNames, n);
  b.vanilla = read_tables(f, kVanillaNames, n);
  return b;
}

void save_policy(const std::filesystem::path& path, const PolicyBundle& bundle) {
  write_file_atomic(path, encode_policy(bundle));
}

PolicyBundle load_policy(const std::filesystem::path& path) {
  return decode_policy(read_file(path), path.string());
}

}  // namespace dvpf::io
