// The content of msg::PolicyField as DVPF uses it (agreed layout, version 1):
//
//   values[cell * values_per_cell + k], cell = the flat 4D lattice index (core::Lattice layout)
//   k = 0..7 : Q(cell, a_k) of the basis actions +x, -x, +y, -y, +z, -z, +yaw, -yaw
//   k = 8    : speed-model weight[cell]          (core::SpeedModel::weight)       } only when
//   k = 9    : speed-model weighted_speed[cell]  (core::SpeedModel::weighted_speed) }
//   values_per_cell = 10
//
// values_per_cell = 8 (Q only) is accepted too: the speed is then a constant scaled speed of
// the planner's options. The speed model's global mean is sum(weighted_speed) / sum(weight)
// (SpeedModel::fit adds memberships summing to 1 per step). The run-time parameters the field
// was learned with (FieldParameters: filter step, temperature, speed prior weight, action
// scale) travel in the message's own fields; 0 there means "not given" (the planner's
// parameters apply). So do the vehicle limits the field was shaped within (PolicyField.limits,
// 0: none) and its provenance (who learned it from what: msg_codec/provenance.hpp), which the
// planner checks before the field flies.
//
// Pure functions (no transport). The core keeps Q action-major (a * cells + s); the message
// is cell-major, so encode/decode transpose.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "dvpf/core/lattice.hpp"
#include "dvpf/core/qmdp_policy.hpp"
#include "dvpf/core/vehicle_limits.hpp"
#include "dvpf/msg/messages.hpp"
#include "dvpf/msg_codec/error.hpp"

namespace dvpf::msg_codec {

inline constexpr std::uint32_t kValuesPerCellQOnly = 8;
inline constexpr std::uint32_t kValuesPerCellWithSpeed = 10;

/// The run-time parameters a field was learned with. 0 (all-zero scale): not given.
struct FieldParameters {
  double dt_s = 0.0;
  double temperature = 0.0;
  double speed_prior_weight = 0.0;
  core::ActionScale scale{0.0, 0.0, 0.0, 0.0};
  /// The vehicle limits the field's speed model was shaped within (0: none / not given).
  core::VehicleLimits limits;
  bool has_scale() const {
    return scale.vx_mps > 0.0 || scale.vy_mps > 0.0 || scale.vz_mps > 0.0 ||
           scale.yaw_rate_radps > 0.0;
  }
};

struct DecodedPolicyField {
  core::LatticeSpec lattice;
  FieldParameters parameters;
  std::uint64_t version = 0;
  msg::Provenance provenance;
  std::vector<float> q;  ///< action-major, 8 * cells
  /// Empty when the message had no speed model (values_per_cell = 8).
  std::vector<double> speed_weight;
  std::vector<double> speed_weighted;
  bool has_speed_model() const { return !speed_weight.empty(); }
};

/// Throws ConversionError on a bad lattice, values_per_cell other than 8 or 10, a size
/// mismatch, non-finite values, negative speed-model entries, or negative / non-finite
/// parameters or limits (an action scale must be all zero or all positive). The provenance is
/// copied as it is (the planner's field checks judge it).
DecodedPolicyField decode_policy_field(const msg::PolicyField& m);

/// The message of a field: q action-major (8 * cells); `speed` may be null (Q only).
/// Throws ConversionError on a size mismatch or a speed model on another lattice.
msg::PolicyField encode_policy_field(const core::Lattice& lattice, std::span<const float> q,
                                     const core::SpeedModel* speed, std::uint64_t version,
                                     const msg::Header& header = {},
                                     const FieldParameters& parameters = {},
                                     const msg::Provenance& provenance = {});

}  // namespace dvpf::msg_codec
