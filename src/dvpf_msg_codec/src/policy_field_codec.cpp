#include "dvpf/msg_codec/policy_field_codec.hpp"

#include <cmath>
#include <string>

#include "dvpf/core/action_basis.hpp"
#include "dvpf/msg_codec/conversions.hpp"

namespace dvpf::msg_codec {

DecodedPolicyField decode_policy_field(const msg::PolicyField& m) {
  DecodedPolicyField d;
  d.lattice = to_core(m.lattice);
  d.version = m.version;
  d.provenance = m.provenance;
  std::size_t cells = 0;
  try {
    cells = core::Lattice(d.lattice).size();
  } catch (const std::invalid_argument& e) {
    throw ConversionError(std::string("PolicyField lattice: ") + e.what());
  }
  const std::uint32_t vpc = m.values_per_cell;
  if (vpc != kValuesPerCellQOnly && vpc != kValuesPerCellWithSpeed) {
    throw ConversionError("PolicyField.values_per_cell = " + std::to_string(vpc) +
                          ": must be 8 (Q) or 10 (Q + speed model)");
  }
  if (m.values.size() != cells * vpc) {
    throw ConversionError("PolicyField.values.size() = " + std::to_string(m.values.size()) +
                          " but the lattice needs " + std::to_string(cells * vpc));
  }
  FieldParameters& fp = d.parameters;
  const auto param = [](const char* name, double v) {
    if (!(std::isfinite(v) && v >= 0.0)) {
      throw ConversionError(std::string("PolicyField.") + name + " = " + std::to_string(v) +
                            ": must be finite and >= 0 (0: not given)");
    }
    return v;
  };
  fp.dt_s = param("dt_s", m.dt_s);
  fp.temperature = param("temperature", m.temperature);
  fp.speed_prior_weight = param("speed_prior_weight", m.speed_prior_weight);
  fp.scale = {
      param("action_scale[0]", m.action_scale[0]), param("action_scale[1]", m.action_scale[1]),
      param("action_scale[2]", m.action_scale[2]), param("action_scale[3]", m.action_scale[3])};
  if (fp.has_scale() && !(fp.scale.vx_mps > 0.0 && fp.scale.vy_mps > 0.0 && fp.scale.vz_mps > 0.0 &&
                          fp.scale.yaw_rate_radps > 0.0)) {
    throw ConversionError("PolicyField.action_scale: all four entries must be > 0 (or all 0)");
  }
  fp.limits = to_core(m.limits);
  d.q.resize(cells * core::kNumActions);
  if (vpc == kValuesPerCellWithSpeed) {
    d.speed_weight.resize(cells);
    d.speed_weighted.resize(cells);
  }
  for (std::size_t s = 0; s < cells; ++s) {
    const float* v = m.values.data() + s * vpc;
    for (std::size_t a = 0; a < static_cast<std::size_t>(core::kNumActions); ++a) {
      if (!std::isfinite(v[a])) {
        throw ConversionError("PolicyField Q of cell " + std::to_string(s) + " action " +
                              std::to_string(a) + " is not finite");
      }
      d.q[a * cells + s] = v[a];
    }
    if (vpc == kValuesPerCellWithSpeed) {
      const double w = static_cast<double>(v[8]);
      const double ws = static_cast<double>(v[9]);
      if (!(std::isfinite(w) && w >= 0.0 && std::isfinite(ws) && ws >= 0.0)) {
        throw ConversionError("PolicyField speed model of cell " + std::to_string(s) +
                              " is negative or not finite (" + std::to_string(w) + ", " +
                              std::to_string(ws) + ")");
      }
      d.speed_weight[s] = w;
      d.speed_weighted[s] = ws;
    }
  }
  return d;
}

msg::PolicyField encode_policy_field(const core::Lattice& lattice, std::span<const float> q,
                                     const core::SpeedModel* speed, std::uint64_t version,
                                     const msg::Header& header, const FieldParameters& parameters,
                                     const msg::Provenance& provenance) {
  const std::size_t cells = lattice.size();
  if (q.size() != cells * core::kNumActions) {
    throw ConversionError("encode_policy_field: q has " + std::to_string(q.size()) +
                          " values, the lattice needs " +
                          std::to_string(cells * core::kNumActions));
  }
  if (speed != nullptr && !(speed->lattice().spec() == lattice.spec())) {
    throw ConversionError("encode_policy_field: the speed model is on another lattice");
  }
  msg::PolicyField m;
  m.header = header;
  m.lattice = to_msg(lattice.spec());
  m.version = version;
  m.values_per_cell = speed != nullptr ? kValuesPerCellWithSpeed : kValuesPerCellQOnly;
  m.dt_s = parameters.dt_s;
  m.temperature = parameters.temperature;
  m.speed_prior_weight = parameters.speed_prior_weight;
  m.action_scale = {parameters.scale.vx_mps, parameters.scale.vy_mps, parameters.scale.vz_mps,
                    parameters.scale.yaw_rate_radps};
  m.limits = to_msg(parameters.limits);
  m.provenance = provenance;
  m.values.resize(cells * m.values_per_cell);
  for (std::size_t s = 0; s < cells; ++s) {
    float* v = m.values.data() + s * m.values_per_cell;
    for (std::size_t a = 0; a < static_cast<std::size_t>(core::kNumActions); ++a) {
      v[a] = q[a * cells + s];
    }
    if (speed != nullptr) {
      v[8] = static_cast<float>(speed->weight()[s]);
      v[9] = static_cast<float>(speed->weighted_speed()[s]);
    }
  }
  return m;
}

}  // namespace dvpf::msg_codec
