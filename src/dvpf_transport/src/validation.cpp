#include "dvpf/msg/validation.hpp"

#include <cmath>
#include <sstream>

#include "dvpf/msg/fields.hpp"

namespace dvpf::msg {
namespace {

constexpr std::uint64_t kMaxCells = std::uint64_t{1} << 32;

template <class V>
std::string str(const V& v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

// Returns a failure naming `type.field` when `v` is not finite.
Validation finite(const char* type, const char* field, double v) {
  if (std::isfinite(v)) return Validation::Ok();
  return Validation::Fail(std::string(type) + "." + field + " is not finite (" + str(v) + ")");
}

// Physical quantities (positions in m, angles in rad, velocities in m/s or rad/s, lattice
// bounds) above this magnitude are absurd for any vehicle this system flies: a sample carrying
// one (1e30 from a broken or hostile sender) is refused like a NaN, before a node clamps it
// into its lattice and acts on it.
constexpr double kMaxPhysicalMagnitude = 1e6;

// Returns a failure naming `type.field` when `v` is not finite or absurdly large.
Validation physical(const char* type, const char* field, double v) {
  if (!std::isfinite(v)) {
    return Validation::Fail(std::string(type) + "." + field + " is not finite (" + str(v) + ")");
  }
  if (std::abs(v) > kMaxPhysicalMagnitude) {
    return Validation::Fail(std::string(type) + "." + field + " = " + str(v) +
                            " is an absurd magnitude (above " + str(kMaxPhysicalMagnitude) + ")");
  }
  return Validation::Ok();
}

#define DVPF_CHECK(expr)    \
  do {                      \
    Validation v_ = (expr); \
    if (!v_.ok) return v_;  \
  } while (false)

#define DVPF_FINITE(type, m, field) DVPF_CHECK(finite(#type, #field, (m).field))
#define DVPF_PHYSICAL(type, m, field) DVPF_CHECK(physical(#type, #field, (m).field))

Validation in_unit(const char* type, const char* field, double v) {
  DVPF_CHECK(finite(type, field, v));
  if (v < 0.0 || v > 1.0) {
    return Validation::Fail(std::string(type) + "." + field + " = " + str(v) +
                            " is outside [0, 1]");
  }
  return Validation::Ok();
}

Validation size_match(const char* type, const char* a, std::size_t na, const char* b,
                      std::size_t nb) {
  if (na == nb) return Validation::Ok();
  return Validation::Fail(std::string(type) + ": " + a + ".size() = " + str(na) + " but " + b +
                          ".size() = " + str(nb));
}

Validation client_id(const char* type, const Correlation& c) {
  if (!c.client_id.empty()) return Validation::Ok();
  return Validation::Fail(std::string(type) + ".correlation.client_id is empty");
}

Validation axis(const char* name, double lo, double hi, std::int32_t bins) {
  const std::string n(name);
  DVPF_CHECK(physical("LatticeSpec", (n + "_min_m").c_str(), lo));
  DVPF_CHECK(physical("LatticeSpec", (n + "_max_m").c_str(), hi));
  if (!(hi > lo)) {
    return Validation::Fail("LatticeSpec." + n + "_max_m = " + str(hi) + " is not above " + n +
                            "_min_m = " + str(lo));
  }
  if (bins < 2) return Validation::Fail("LatticeSpec." + n + "_bins = " + str(bins) + " < 2");
  return Validation::Ok();
}

}  // namespace

std::uint64_t cell_count_xyz(const LatticeSpec& s) {
  if (s.x_bins <= 0 || s.y_bins <= 0 || s.z_bins <= 0) return 0;
  return static_cast<std::uint64_t>(s.x_bins) * static_cast<std::uint64_t>(s.y_bins) *
         static_cast<std::uint64_t>(s.z_bins);
}

std::uint64_t cell_count(const LatticeSpec& s) {
  if (s.yaw_bins <= 0) return 0;
  return cell_count_xyz(s) * static_cast<std::uint64_t>(s.yaw_bins);
}

const char* type_name(MsgKind kind) {
  return visit_kind(kind, [](auto t) { return MsgTraits<typename decltype(t)::type>::name; });
}

Validation validate(const LatticeSpec& m) {
  DVPF_CHECK(axis("x", m.x_min_m, m.x_max_m, m.x_bins));
  DVPF_CHECK(axis("y", m.y_min_m, m.y_max_m, m.y_bins));
  DVPF_CHECK(axis("z", m.z_min_m, m.z_max_m, m.z_bins));
  if (m.yaw_bins < 3) return Validation::Fail("LatticeSpec.yaw_bins = " + str(m.yaw_bins) + " < 3");
  if (cell_count(m) > kMaxCells) {
    return Validation::Fail("LatticeSpec has " + str(cell_count(m)) + " cells (more than 2^32)");
  }
  return Validation::Ok();
}

Validation validate(const PoseStamped& m) {
  DVPF_PHYSICAL(PoseStamped, m, x_m);
  DVPF_PHYSICAL(PoseStamped, m, y_m);
  DVPF_PHYSICAL(PoseStamped, m, z_m);
  DVPF_PHYSICAL(PoseStamped, m, roll_rad);
  DVPF_PHYSICAL(PoseStamped, m, pitch_rad);
  DVPF_PHYSICAL(PoseStamped, m, yaw_rad);
  return Validation::Ok();
}

Validation validate(const Odometry& m) {
  DVPF_PHYSICAL(Odometry, m, x_m);
  DVPF_PHYSICAL(Odometry, m, y_m);
  DVPF_PHYSICAL(Odometry, m, z_m);
  DVPF_PHYSICAL(Odometry, m, roll_rad);
  DVPF_PHYSICAL(Odometry, m, pitch_rad);
  DVPF_PHYSICAL(Odometry, m, yaw_rad);
  DVPF_PHYSICAL(Odometry, m, vx_mps);
  DVPF_PHYSICAL(Odometry, m, vy_mps);
  DVPF_PHYSICAL(Odometry, m, vz_mps);
  DVPF_PHYSICAL(Odometry, m, yaw_rate_radps);
  for (std::size_t i = 0; i < m.covariance.size(); ++i) {
    DVPF_CHECK(finite("Odometry", ("covariance[" + str(i) + "]").c_str(), m.covariance[i]));
  }
  return Validation::Ok();
}

Validation validate(const VelocityCommand& m) {
  DVPF_PHYSICAL(VelocityCommand, m, vx_mps);
  DVPF_PHYSICAL(VelocityCommand, m, vy_mps);
  DVPF_PHYSICAL(VelocityCommand, m, vz_mps);
  DVPF_PHYSICAL(VelocityCommand, m, yaw_rate_radps);
  return Validation::Ok();
}

Validation validate(const VehicleStatus& m) {
  if (m.mode > kVehicleModeMax) {
    return Validation::Fail("VehicleStatus.mode = " + str(int{m.mode}) + " is unknown");
  }
  DVPF_CHECK(in_unit("VehicleStatus", "battery_fraction", m.battery_fraction));
  DVPF_FINITE(VehicleStatus, m, last_command_age_s);
  const std::pair<const char*, double> limits[] = {{"max_speed_xy_mps", m.max_speed_xy_mps},
                                                   {"max_speed_z_mps", m.max_speed_z_mps},
                                                   {"max_yaw_rate_radps", m.max_yaw_rate_radps},
                                                   {"max_accel_mps2", m.max_accel_mps2},
                                                   {"saturation_bound", m.saturation_bound}};
  for (const auto& [field, v] : limits) {
    DVPF_CHECK(finite("VehicleStatus", field, v));
    if (v < 0.0) {
      return Validation::Fail(std::string("VehicleStatus.") + field + " = " + str(v) +
                              " is negative");
    }
  }
  return Validation::Ok();
}

Validation validate(const Clock& m) {
  if (m.clock_ns < 0)
    return Validation::Fail("Clock.clock_ns = " + str(m.clock_ns) + " is negative");
  return Validation::Ok();
}

Validation validate(const Heartbeat& m) {
  if (m.health > kHealthMax) {
    return Validation::Fail("Heartbeat.health = " + str(int{m.health}) + " is unknown");
  }
  return Validation::Ok();
}

Validation validate(const PointCloud& m) {
  if (m.xyz_m.size() % 3 != 0) {
    return Validation::Fail("PointCloud.xyz_m.size() = " + str(m.xyz_m.size()) +
                            " is not a multiple of 3");
  }
  if (!m.rgb.empty())
    DVPF_CHECK(size_match("PointCloud", "rgb", m.rgb.size(), "xyz_m", m.xyz_m.size()));
  for (std::size_t i = 0; i < m.xyz_m.size(); ++i) {
    if (!std::isfinite(m.xyz_m[i])) {
      return Validation::Fail("PointCloud.xyz_m[" + str(i) + "] is not finite (" + str(m.xyz_m[i]) +
                              ")");
    }
  }
  return Validation::Ok();
}

Validation validate(const VoxelGrid& m) {
  DVPF_CHECK(validate(m.lattice));
  DVPF_CHECK(size_match("VoxelGrid", "indices", m.indices.size(), "occupancy", m.occupancy.size()));
  const std::uint64_t cells = cell_count_xyz(m.lattice);
  for (std::size_t i = 0; i < m.indices.size(); ++i) {
    if (m.indices[i] >= cells) {
      return Validation::Fail("VoxelGrid.indices[" + str(i) + "] = " + str(m.indices[i]) +
                              " is outside the " + str(cells) + " cells");
    }
    DVPF_CHECK(in_unit("VoxelGrid", ("occupancy[" + str(i) + "]").c_str(),
                       static_cast<double>(m.occupancy[i])));
  }
  return Validation::Ok();
}

Validation validate(const SparseBelief& m) {
  DVPF_CHECK(validate(m.lattice));
  DVPF_CHECK(size_match("SparseBelief", "indices", m.indices.size(), "probabilities",
                        m.probabilities.size()));
  const std::uint64_t cells = cell_count(m.lattice);
  double sum = 0.0;
  for (std::size_t i = 0; i < m.indices.size(); ++i) {
    if (m.indices[i] >= cells) {
      return Validation::Fail("SparseBelief.indices[" + str(i) + "] = " + str(m.indices[i]) +
                              " is outside the " + str(cells) + " cells");
    }
    const double p = m.probabilities[i];
    if (!std::isfinite(p) || p < 0.0) {
      return Validation::Fail("SparseBelief.probabilities[" + str(i) + "] = " + str(p) +
                              " is not a finite non-negative mass");
    }
    sum += p;
  }
  if (!m.indices.empty() && std::abs(sum - 1.0) > kBeliefMassTolerance) {
    return Validation::Fail("SparseBelief.probabilities sum to " + str(sum) + ", not 1");
  }
  DVPF_PHYSICAL(SparseBelief, m, mean_x_m);
  DVPF_PHYSICAL(SparseBelief, m, mean_y_m);
  DVPF_PHYSICAL(SparseBelief, m, mean_z_m);
  DVPF_PHYSICAL(SparseBelief, m, mean_yaw_rad);
  return Validation::Ok();
}

Validation validate(const TransitionModel& m) {
  DVPF_CHECK(validate(m.lattice));
  DVPF_FINITE(TransitionModel, m, dt_s);
  if (!(m.dt_s > 0.0)) return Validation::Fail("TransitionModel.dt_s = " + str(m.dt_s) + " <= 0");
  for (std::size_t i = 0; i < m.kernels.size(); ++i) {
    if (!std::isfinite(m.kernels[i]) || m.kernels[i] < 0.0) {
      return Validation::Fail("TransitionModel.kernels[" + str(i) + "] = " + str(m.kernels[i]) +
                              " is not a finite non-negative probability");
    }
  }
  return Validation::Ok();
}

Validation validate(const PolicyField& m) {
  DVPF_CHECK(validate(m.lattice));
  if (m.values_per_cell < 1) return Validation::Fail("PolicyField.values_per_cell = 0");
  const auto param = [](const char* name, double v) {
    return std::isfinite(v) && v >= 0.0
               ? Validation::Ok()
               : Validation::Fail(std::string("PolicyField.") + name + " = " + str(v) +
                                  ": must be finite and >= 0 (0: not given)");
  };
  DVPF_CHECK(param("dt_s", m.dt_s));
  DVPF_CHECK(param("temperature", m.temperature));
  DVPF_CHECK(param("speed_prior_weight", m.speed_prior_weight));
  for (double v : m.action_scale) DVPF_CHECK(param("action_scale", v));
  DVPF_CHECK(param("limits.max_speed_xy_mps", m.limits.max_speed_xy_mps));
  DVPF_CHECK(param("limits.max_speed_z_mps", m.limits.max_speed_z_mps));
  DVPF_CHECK(param("limits.max_yaw_rate_radps", m.limits.max_yaw_rate_radps));
  DVPF_CHECK(param("limits.max_accel_mps2", m.limits.max_accel_mps2));
  const std::uint64_t expected = cell_count(m.lattice) * m.values_per_cell;
  if (m.values.size() != expected) {
    return Validation::Fail("PolicyField.values.size() = " + str(m.values.size()) +
                            " but the lattice needs " + str(expected) + " (cells x " +
                            str(m.values_per_cell) + ")");
  }
  for (std::size_t i = 0; i < m.values.size(); ++i) {
    if (!std::isfinite(m.values[i])) {
      return Validation::Fail("PolicyField.values[" + str(i) + "] is not finite (" +
                              str(m.values[i]) + ")");
    }
  }
  return Validation::Ok();
}

Validation validate(const FieldApproval& m) { return client_id("FieldApproval", m.correlation); }

Validation validate(const FieldApprovalReply& m) {
  return client_id("FieldApprovalReply", m.correlation);
}

Validation validate(const OperatorRequest& m) {
  DVPF_CHECK(client_id("OperatorRequest", m.correlation));
  if (m.command > kOperatorCommandMax) {
    return Validation::Fail("OperatorRequest.command = " + str(int{m.command}) + " is unknown");
  }
  DVPF_FINITE(OperatorRequest, m, height_m);
  return Validation::Ok();
}

Validation validate(const OperatorReply& m) {
  DVPF_CHECK(client_id("OperatorReply", m.correlation));
  if (m.mode > kVehicleModeMax) {
    return Validation::Fail("OperatorReply.mode = " + str(int{m.mode}) + " is unknown");
  }
  return Validation::Ok();
}

Validation validate(const LearnerRequest& m) { return client_id("LearnerRequest", m.correlation); }

Validation validate(const LearnerReply& m) {
  DVPF_CHECK(client_id("LearnerReply", m.correlation));
  for (std::size_t i = 0; i < m.metrics.size(); ++i) {
    // A metric may legitimately be inf (e.g. an unbounded loss); NaN is not reportable.
    if (std::isnan(m.metrics[i].value)) {
      return Validation::Fail("LearnerReply.metrics[" + str(i) + "] (" + m.metrics[i].name +
                              ") is NaN");
    }
  }
  return Validation::Ok();
}

Validation validate(const LearnerProgress& m) {
  DVPF_CHECK(client_id("LearnerProgress", m.correlation));
  DVPF_CHECK(in_unit("LearnerProgress", "fraction", static_cast<double>(m.fraction)));
  if (std::isnan(m.loss)) return Validation::Fail("LearnerProgress.loss is NaN");
  return Validation::Ok();
}

}  // namespace dvpf::msg
