#include "dvpf/io/model_file.hpp"

#include <array>
#include <limits>
#include <stdexcept>

#include "dvpf/io/atomic_file.hpp"
#include "dvpf/io/io_error.hpp"

namespace dvpf::io {

void add_lattice_sections(SectionFileWriter& writer, const core::LatticeSpec& spec) {
  const std::array<double, 6> bounds = {spec.x.min_m, spec.x.max_m, spec.y.min_m,
                                        spec.y.max_m, spec.z.min_m, spec.z.max_m};
  const std::array<std::int64_t, 4> bins = {spec.x.bins, spec.y.bins, spec.z.bins, spec.yaw_bins};
  writer.add_f64("lattice_bounds", {3, 2}, bounds);
  writer.add_i64("lattice_bins", {4}, bins);
}

core::LatticeSpec read_lattice_sections(const SectionFile& file) {
  const Section& b = file.require("lattice_bounds", DType::kF64, {3, 2});
  const Section& n = file.require("lattice_bins", DType::kI64, {4});
  for (std::size_t i = 0; i < 4; ++i) {
    if (n.i64[i] < 0 || n.i64[i] > std::numeric_limits<int>::max()) {
      throw IoError({file.source()},
                    "section 'lattice_bins' value " + std::to_string(n.i64[i]) + " out of range");
    }
  }
  core::LatticeSpec spec;
  spec.x = {b.f64[0], b.f64[1], static_cast<int>(n.i64[0])};
  spec.y = {b.f64[2], b.f64[3], static_cast<int>(n.i64[1])};
  spec.z = {b.f64[4], b.f64[5], static_cast<int>(n.i64[2])};
  spec.yaw_bins = static_cast<int>(n.i64[3]);
  try {
    core::Lattice check(spec);
  } catch (const std::invalid_argument& e) {
    throw IoError({file.source()}, std::string("invalid lattice: ") + e.what());
  }
  return spec;
}

std::string encode_dynamics_model(const core::DynamicsModel& model) {
  SectionFileWriter w(std::string(kTransitionMagic), kTransitionVersion);
  add_lattice_sections(w, model.lattice);
  const std::array<double, 1> dt = {model.dt_s};
  w.add_f64("dt_s", {1}, dt);
  const std::array<double, 4> scale = {model.scale.vx_mps, model.scale.vy_mps, model.scale.vz_mps,
                                       model.scale.yaw_rate_radps};
  w.add_f64("action_scale", {4}, scale);
  std::vector<double> logits;
  logits.reserve(core::kNumActions * core::kKernelTaps);
  for (int j = 0; j < core::kNumActions; ++j) {
    const core::Kernel& l = model.transition.logits(j);
    logits.insert(logits.end(), l.begin(), l.end());
  }
  w.add_f64("logits", {core::kNumActions, core::kKernelTaps}, logits);
  if (model.speed_scaled) {  // optional: absent in the paper's (and older) models
    const std::array<std::int64_t, 1> flag = {1};
    w.add_i64("speed_scaled", {1}, flag);
  }
  return w.bytes();
}

core::DynamicsModel decode_dynamics_model(std::string_view bytes, const std::string& source) {
  static constexpr std::array<std::uint32_t, 1> kVersions = {kTransitionVersion};
  const SectionFile file = SectionFile::parse(bytes, source, kTransitionMagic, kVersions);
  core::DynamicsModel model;
  model.lattice = read_lattice_sections(file);
  model.dt_s = file.require("dt_s", DType::kF64, {1}).f64[0];
  if (!(model.dt_s > 0.0)) {
    throw IoError({source}, "section 'dt_s' must be > 0, got " + std::to_string(model.dt_s));
  }
  const std::vector<double>& s = file.require("action_scale", DType::kF64, {4}).f64;
  model.scale = {s[0], s[1], s[2], s[3]};
  try {
    core::ActionBasis check(model.scale);
  } catch (const std::invalid_argument& e) {
    throw IoError({source}, std::string("section 'action_scale': ") + e.what());
  }
  const std::vector<double>& l =
      file.require("logits", DType::kF64, {core::kNumActions, core::kKernelTaps}).f64;
  std::array<core::Kernel, core::kNumActions> logits{};
  for (std::size_t j = 0; j < core::kNumActions; ++j) {
    for (std::size_t k = 0; k < core::kKernelTaps; ++k) logits[j][k] = l[j * core::kKernelTaps + k];
  }
  try {
    model.transition = core::TransitionModel::from_logits(logits);
  } catch (const std::invalid_argument& e) {
    throw IoError({source}, std::string("section 'logits': ") + e.what());
  }
  if (file.find("speed_scaled") != nullptr) {
    const std::int64_t flag = file.require("speed_scaled", DType::kI64, {1}).i64[0];
    if (flag != 0 && flag != 1) {
      throw IoError({source}, "section 'speed_scaled' must be 0 or 1, got " + std::to_string(flag));
    }
    model.speed_scaled = flag == 1;
  }
  return model;
}

void save_dynamics_model(const std::filesystem::path& path, const core::DynamicsModel& model) {
  write_file_atomic(path, encode_dynamics_model(model));
}

core::DynamicsModel load_dynamics_model(const std::filesystem::path& path) {
  return decode_dynamics_model(read_file(path), path.string());
}

}  // namespace dvpf::io
