#include "dvpf/core/belief_filter.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <Eigen/LU>

namespace dvpf::core {

ObservationModel ObservationModel::from_lattice(const Lattice& lattice, double cell_fraction) {
  ObservationModel m;
  m.covariance.setZero();
  for (int a = 0; a < 4; ++a) {
    const double s = cell_fraction * lattice.cell(a);
    m.covariance(a, a) = s * s;
  }
  return m;
}

void ObservationModel::validate() const {
  if (!covariance.allFinite()) {
    throw std::invalid_argument("observation model: covariance has non-finite entries");
  }
  if (!covariance.isApprox(covariance.transpose(), 1e-12)) {
    throw std::invalid_argument("observation model: covariance is not symmetric");
  }
  Eigen::LLT<Eigen::Matrix4d> llt(covariance);
  if (llt.info() != Eigen::Success) {
    throw std::invalid_argument("observation model: covariance is not positive definite");
  }
  if (!(gate_sigma > 0.0) || !std::isfinite(gate_sigma)) {
    throw std::invalid_argument("observation model: gate_sigma must be finite and > 0");
  }
}

namespace {

void check_size(const Lattice& lattice, std::size_t n, const char* what) {
  if (n != lattice.size()) {
    std::ostringstream err;
    err << what << " has " << n << " cells, lattice " << lattice.size();
    throw std::invalid_argument(err.str());
  }
}

void check_observation(const State4& o) {
  if (!o.allFinite()) {
    std::ostringstream err;
    err << "observation is not finite: " << o.transpose();
    throw std::invalid_argument(err.str());
  }
}

// exp(-(q - qmin) / 2), flushed to zero well before the result turns subnormal (subnormal
// arithmetic is two orders of magnitude slower, and such cells are pruned anyway).
inline double likelihood_ratio(double q, double qmin) {
  const double e = 0.5 * (q - qmin);
  return e < 600.0 ? std::exp(-e) : 0.0;
}

inline double mahalanobis2(const Eigen::Matrix4d& P, double d0, double d1, double d2, double d3) {
  const Eigen::Vector4d d(d0, d1, d2, d3);
  return d.dot(P * d);
}

}  // namespace

void predict_dense(const Lattice& lattice, const Kernel& kernel, std::span<const double> in,
                   std::span<double> out) {
  check_size(lattice, in.size(), "predict_dense input");
  check_size(lattice, out.size(), "predict_dense output");
  if (in.data() == out.data()) throw std::invalid_argument("predict_dense: out aliases in");
  std::fill(out.begin(), out.end(), 0.0);
  const int nx = lattice.nx();
  for (int iyaw = 0; iyaw < lattice.nyaw(); ++iyaw) {
    for (int iz = 0; iz < lattice.nz(); ++iz) {
      for (int iy = 0; iy < lattice.ny(); ++iy) {
        const Coord4 c{0, iy, iz, iyaw};
        const double* s = in.data() + lattice.index(c);
        for (int dyaw = -1; dyaw <= 1; ++dyaw) {
          for (int dz = -1; dz <= 1; ++dz) {
            for (int dy = -1; dy <= 1; ++dy) {
              const double wm = kernel[static_cast<std::size_t>(tap_index(-1, dy, dz, dyaw))];
              const double w0 = kernel[static_cast<std::size_t>(tap_index(0, dy, dz, dyaw))];
              const double wp = kernel[static_cast<std::size_t>(tap_index(1, dy, dz, dyaw))];
              if (wm == 0.0 && w0 == 0.0 && wp == 0.0) continue;
              double* o = out.data() + lattice.neighbour(c, 0, dy, dz, dyaw);
              // Target x receives w0 from x, wm from x+1 (moving -x) and wp from x-1 (+x);
              // the edges also keep what would leave the lattice (fold).
              o[0] += (w0 + wm) * s[0] + wm * s[1];
              for (int ix = 1; ix < nx - 1; ++ix) {
                o[ix] += w0 * s[ix] + wm * s[ix + 1] + wp * s[ix - 1];
              }
              o[nx - 1] += (w0 + wp) * s[nx - 1] + wp * s[nx - 2];
            }
          }
        }
      }
    }
  }
}

CorrectionResult correct_dense(const Lattice& lattice, const ObservationModel& model,
                               const State4& observation, std::span<double> belief) {
  check_size(lattice, belief.size(), "correct_dense belief");
  check_observation(observation);
  const Eigen::Matrix4d P = model.covariance.inverse();
  // Visits every cell with mass in layout order with its squared Mahalanobis distance.
  const auto for_each_cell = [&](auto&& f) {
    std::size_t i = 0;
    for (int iyaw = 0; iyaw < lattice.nyaw(); ++iyaw) {
      const double d3 = wrap_angle(lattice.point(Coord4{0, 0, 0, iyaw})[3] - observation[3]);
      for (int iz = 0; iz < lattice.nz(); ++iz) {
        const double d2 = lattice.point(Coord4{0, 0, iz, 0})[2] - observation[2];
        for (int iy = 0; iy < lattice.ny(); ++iy) {
          const double d1 = lattice.point(Coord4{0, iy, 0, 0})[1] - observation[1];
          const double x0 = lattice.spec().x.min_m - observation[0];
          for (int ix = 0; ix < lattice.nx(); ++ix, ++i) {
            if (belief[i] <= 0.0) continue;
            f(i, mahalanobis2(P, x0 + ix * lattice.cell(0), d1, d2, d3));
          }
        }
      }
    }
  };
  double qmin = std::numeric_limits<double>::infinity();
  for_each_cell([&](std::size_t, double q) { qmin = std::min(qmin, q); });
  CorrectionResult r;
  r.min_mahalanobis = std::sqrt(qmin);
  if (!(r.min_mahalanobis <= model.gate_sigma)) {
    SparseBelief::from_memberships(lattice.memberships(observation)).to_dense(belief);
    r.reinitialised = true;
    return r;
  }
  double sum = 0.0;
  for_each_cell([&](std::size_t i, double q) {
    belief[i] *= likelihood_ratio(q, qmin);
    sum += belief[i];
  });
  // Normalise; probabilities below 1e-200 are flushed to zero so later predictions never
  // compute on subnormals (far below any threshold that matters).
  const double inv = 1.0 / sum;
  for (double& p : belief) p = p * inv < 1e-200 ? 0.0 : p * inv;
  return r;
}

void predict_sparse_into(const Lattice& lattice, const Kernel& kernel, const SparseBelief& in,
                         std::span<double> scratch, std::span<std::uint8_t> flags,
                         std::vector<std::uint32_t>& touched) {
  // Nonzero taps with their offsets, and the flat-index offset used for interior cells (all
  // four coordinates at least one cell away from an edge: no fold and no wrap needed).
  std::array<std::array<int, 4>, kKernelTaps> offsets{};
  std::array<std::ptrdiff_t, kKernelTaps> flat{};
  std::array<double, kKernelTaps> weights{};
  int taps = 0;
  for (int k = 0; k < kKernelTaps; ++k) {
    const double w = kernel[static_cast<std::size_t>(k)];
    if (!(w > 0.0)) continue;
    const auto o = tap_offset(k);
    offsets[static_cast<std::size_t>(taps)] = o;
    std::ptrdiff_t f = 0;
    for (int a = 0; a < 4; ++a) {
      f += static_cast<std::ptrdiff_t>(lattice.stride(a)) * o[static_cast<std::size_t>(a)];
    }
    flat[static_cast<std::size_t>(taps)] = f;
    weights[static_cast<std::size_t>(taps)] = w;
    ++taps;
  }
  const auto mark = [&](std::size_t t) {
    if (!flags[t]) {
      flags[t] = 1;
      touched.push_back(static_cast<std::uint32_t>(t));
    }
  };
  for (std::size_t i = 0; i < in.size(); ++i) {
    const std::size_t idx = in.index[i];
    const Coord4 c = lattice.coord(idx);
    const double p = in.prob[i];
    bool interior = true;
    for (int a = 0; a < 4; ++a) {
      interior = interior && c[static_cast<std::size_t>(a)] > 0 &&
                 c[static_cast<std::size_t>(a)] < lattice.bins(a) - 1;
    }
    if (interior) {
      for (int k = 0; k < taps; ++k) {
        const std::size_t t = static_cast<std::size_t>(static_cast<std::ptrdiff_t>(idx) +
                                                       flat[static_cast<std::size_t>(k)]);
        scratch[t] += weights[static_cast<std::size_t>(k)] * p;
        mark(t);
      }
    } else {
      for (int k = 0; k < taps; ++k) {
        const auto& o = offsets[static_cast<std::size_t>(k)];
        const std::size_t t = lattice.neighbour(c, o[0], o[1], o[2], o[3]);
        scratch[t] += weights[static_cast<std::size_t>(k)] * p;
        mark(t);
      }
    }
  }
}

BeliefFilter::BeliefFilter(const Lattice& lattice, const Options& options)
    : lattice_(lattice), options_(options) {
  options_.observation.validate();
  if (!(options_.prune_threshold >= 0.0)) {
    throw std::invalid_argument("BeliefFilter: prune_threshold must be >= 0");
  }
  precision_ = options_.observation.covariance.inverse();
  scratch_.assign(lattice_.size(), 0.0);
  touched_.assign(lattice_.size(), 0);
  touched_list_.reserve(4096);
  belief_.index.reserve(4096);
  belief_.prob.reserve(4096);
  log_lik_.reserve(4096);
  for (int a = 0; a < 4; ++a) {
    axis_delta_[static_cast<std::size_t>(a)].assign(static_cast<std::size_t>(lattice_.bins(a)),
                                                    0.0);
  }
}

void BeliefFilter::reset(const State4& state) {
  // Reuses the support vectors (no allocation once they have grown).
  belief_.assign_memberships(lattice_.memberships(state));
}

void BeliefFilter::reset(const SparseBelief& b) {
  if (b.index.size() != b.prob.size()) {
    throw std::invalid_argument("belief has " + std::to_string(b.index.size()) + " indices but " +
                                std::to_string(b.prob.size()) + " probabilities");
  }
  double mass = 0.0;
  for (std::size_t i = 0; i < b.size(); ++i) {
    if (b.index[i] >= lattice_.size()) {
      throw std::invalid_argument("belief index " + std::to_string(b.index[i]) +
                                  " outside the lattice (" + std::to_string(lattice_.size()) +
                                  " cells)");
    }
    if (!std::isfinite(b.prob[i]) || b.prob[i] < 0.0) {
      throw std::invalid_argument("belief probability " + std::to_string(i) +
                                  " is negative or not finite");
    }
    if (i > 0 && b.index[i] <= b.index[i - 1]) {
      throw std::invalid_argument("belief indices must be sorted and unique");
    }
    mass += b.prob[i];
  }
  if (std::abs(mass - 1.0) > 1e-6) {
    throw std::invalid_argument("belief mass is " + std::to_string(mass) + ", expected 1");
  }
  belief_ = b;
}

void BeliefFilter::gather_from_scratch() {
  belief_.clear();
  for (std::uint32_t t : touched_list_) {
    belief_.index.push_back(t);
    belief_.prob.push_back(scratch_[t]);
    scratch_[t] = 0.0;
    touched_[t] = 0;
  }
  touched_list_.clear();
}

void BeliefFilter::predict(const Kernel& blended_kernel) {
  predict_sparse_into(lattice_, blended_kernel, belief_, scratch_, touched_, touched_list_);
  gather_from_scratch();
}

CorrectionResult BeliefFilter::correct(const State4& o) {
  check_observation(o);
  CorrectionResult r;
  // Per-axis displacements of the lattice coordinates from the observation (yaw wrapped).
  for (int a = 0; a < 4; ++a) {
    auto& d = axis_delta_[static_cast<std::size_t>(a)];
    for (int i = 0; i < lattice_.bins(a); ++i) {
      Coord4 c{0, 0, 0, 0};
      c[static_cast<std::size_t>(a)] = i;
      const double v = lattice_.point(c)[a] - o[a];
      d[static_cast<std::size_t>(i)] = a == 3 ? wrap_angle(v) : v;
    }
  }
  const Eigen::Matrix4d& P = precision_;
  const std::size_t n = belief_.size();
  log_lik_.resize(n);
  double qmin = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    const Coord4 c = lattice_.coord(belief_.index[i]);
    const Eigen::Vector4d d(axis_delta_[0][static_cast<std::size_t>(c[0])],
                            axis_delta_[1][static_cast<std::size_t>(c[1])],
                            axis_delta_[2][static_cast<std::size_t>(c[2])],
                            axis_delta_[3][static_cast<std::size_t>(c[3])]);
    const double q = d.dot(P * d);
    log_lik_[i] = q;
    if (belief_.prob[i] > 0.0) qmin = std::min(qmin, q);
  }
  r.min_mahalanobis = std::sqrt(qmin);
  if (!(r.min_mahalanobis <= options_.observation.gate_sigma)) {
    reset(o);
    r.reinitialised = true;
    return r;
  }
  double sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    belief_.prob[i] *= likelihood_ratio(log_lik_[i], qmin);
    sum += belief_.prob[i];
  }
  // Normalise and prune; the survivors go through the dense scratch to come out sorted.
  const double inv = 1.0 / sum;
  std::size_t out = 0;
  double kept = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double p = belief_.prob[i] * inv;
    if (p > options_.prune_threshold) {
      belief_.index[out] = belief_.index[i];
      scratch_[belief_.index[i]] = p;
      kept += p;
      ++out;
    }
  }
  belief_.index.resize(out);
  belief_.prob.resize(out);
  std::sort(belief_.index.begin(), belief_.index.end());
  const double inv_kept = 1.0 / kept;
  for (std::size_t i = 0; i < out; ++i) {
    double& cell = scratch_[belief_.index[i]];
    belief_.prob[i] = cell * inv_kept;
    cell = 0.0;
  }
  return r;
}

}  // namespace dvpf::core
