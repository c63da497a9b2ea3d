#include "dvpf/core/belief_filter.hpp"

#include <algorithm>
#include <atomic>
#include <cassert>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#if defined(__AVX__)
#include <immintrin.h>
#endif

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include "worker_pool.hpp"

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

namespace {

// Dense prediction, gathered per target row (one (y, z, yaw) row of nx cells along x).
//
// Push form with the fold: target y receives from every source sy with clamp(sy + dy) = y, so
// at an edge one (dy) group has two source rows and the opposite group none; yaw wraps. Over
// the 3 x 3 x 3 (dy, dz, dyaw) groups a target row always has exactly 27 (group, source row)
// pairs. Along x the three taps of a group are gathered as three partial sums over the pairs,
//   A_m[x] = sum_p wm_p s_p[x],  A_0[x] = sum_p w0_p s_p[x],  A_p[x] = sum_p wp_p s_p[x],
// and out[x] = A_0[x] + A_m[x + 1] + A_p[x - 1] (A_m[nx] = A_p[-1] = 0), plus the x fold:
// out[0] += A_m[0], out[nx - 1] += A_p[nx - 1]. Every load is a plain (unshifted) row load and
// every output cell is written once, by one thread, in a fixed order of operations: the result
// is bit-identical for every thread count and every split of the rows.
constexpr int kRowPairs = 27;

// x cells per chunk of the partial sums (stack buffers); rows longer than this are done in
// several chunks with one halo cell of A_m / A_p at each inner chunk boundary.
constexpr int kChunk = 256;

#if defined(__GNUC__) && defined(__AVX512F__)
constexpr int kLanes = 8;
#elif defined(__GNUC__) && defined(__AVX__)
constexpr int kLanes = 4;
#elif defined(__GNUC__)
constexpr int kLanes = 2;
#endif

#if defined(__GNUC__)
// GCC/Clang vector extensions: kLanes doubles, the native register width (no -Wpsabi issue).
typedef double VecD __attribute__((vector_size(kLanes * sizeof(double))));
inline VecD load_vec(const double* p) {
  VecD v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
// All lanes = *w (one broadcast load).
inline VecD splat(const double* w) {
#if defined(__AVX512F__)
  return _mm512_set1_pd(*w);
#elif defined(__AVX__)
  return _mm256_broadcast_sd(w);
#else
  VecD v;
  for (int i = 0; i < kLanes; ++i) v[i] = *w;
  return v;
#endif
}
// acc + w * p, fused where the target has FMA (the scalar tail uses std::fma then too, so both
// paths round the same way).
inline VecD madd(VecD acc, VecD w, VecD p) {
#if defined(__FMA__) && defined(__AVX512F__)
  return _mm512_fmadd_pd(w, p, acc);
#elif defined(__FMA__)
  return _mm256_fmadd_pd(w, p, acc);
#else
  return acc + w * p;
#endif
}
#endif

inline double madd(double acc, double w, double p) {
#if defined(__FMA__)
  return std::fma(w, p, acc);
#else
  return acc + w * p;
#endif
}

// The 27 pairs of one target row: source row pointers and the (wm, w0, wp) of each pair's group.
struct RowPairs {
  std::array<const double*, kRowPairs> src{};
  std::array<const double*, kRowPairs> w{};  // 3 weights: wm, w0, wp
};

// Per-group x-tap weights of a kernel: weights[g] = {wm, w0, wp},
// g = ((dyaw + 1) * 3 + (dz + 1)) * 3 + (dy + 1).
using GroupWeights = std::array<std::array<double, 3>, 27>;

GroupWeights group_weights(const Kernel& kernel) {
  GroupWeights gw{};
  for (int g = 0; g < 27; ++g) {
    const int dy = g % 3 - 1, dz = (g / 3) % 3 - 1, dyaw = g / 9 - 1;
    for (int dx = -1; dx <= 1; ++dx) {
      gw[static_cast<std::size_t>(g)][static_cast<std::size_t>(dx + 1)] =
          kernel[static_cast<std::size_t>(tap_index(dx, dy, dz, dyaw))];
    }
  }
  return gw;
}

// Source coordinates s in [0, n) with clamp(s + d) = t, in increasing order (0, 1 or 2).
inline int fold_sources(int t, int d, int n, int (&s)[2]) {
  int count = 0;
  for (int c = t - d - 1; c <= t - d + 1; ++c) {
    if (c < 0 || c >= n) continue;
    const int to = std::clamp(c + d, 0, n - 1);
    if (to == t) s[count++] = c;
  }
  return count;
}

RowPairs row_pairs(const Lattice& l, const GroupWeights& gw, const double* in, int iy, int iz,
                   int iyaw) {
  RowPairs rp;
  int count = 0;
  const std::size_t nx = static_cast<std::size_t>(l.nx());
  for (int dyaw = -1; dyaw <= 1; ++dyaw) {
    int syaw = iyaw - dyaw;
    syaw = syaw < 0 ? syaw + l.nyaw() : (syaw >= l.nyaw() ? syaw - l.nyaw() : syaw);
    for (int dz = -1; dz <= 1; ++dz) {
      int sz[2];
      const int nzs = fold_sources(iz, dz, l.nz(), sz);
      for (int dy = -1; dy <= 1; ++dy) {
        int sy[2];
        const int nys = fold_sources(iy, dy, l.ny(), sy);
        const auto g = static_cast<std::size_t>(((dyaw + 1) * 3 + (dz + 1)) * 3 + (dy + 1));
        for (int a = 0; a < nzs; ++a) {
          for (int b = 0; b < nys; ++b) {
            const std::size_t row =
                (static_cast<std::size_t>(syaw) * static_cast<std::size_t>(l.nz()) +
                 static_cast<std::size_t>(sz[a])) *
                    static_cast<std::size_t>(l.ny()) +
                static_cast<std::size_t>(sy[b]);
            rp.src[static_cast<std::size_t>(count)] = in + row * nx;
            rp.w[static_cast<std::size_t>(count)] = gw[g].data();
            ++count;
          }
        }
      }
    }
  }
  // Every source row reaches exactly one target row per group: 3 sources per axis and target.
  assert(count == kRowPairs);
  return rp;
}

// Partial sums of one x range [x0, x0 + len) into am, a0, ap (len <= kChunk).
void partial_sums(const RowPairs& rp, int x0, int len, double* am, double* a0, double* ap) {
  int x = 0;
#if defined(__GNUC__)
  // Blocks of kVecs vectors: 3 * kVecs accumulators + 3 broadcast weights + the loads. With
  // AVX2 (16 ymm registers) 2 vectors measured fastest (3 and 4 spill or fold the loads into
  // the FMAs); AVX-512 has 32 zmm registers (4 there: not measured on this project's hosts).
  constexpr int kVecs = kLanes == 8 ? 4 : 2;
  for (; x + kVecs * kLanes <= len; x += kVecs * kLanes) {
    VecD vm[kVecs] = {}, v0[kVecs] = {}, vp[kVecs] = {};
    for (int p = 0; p < kRowPairs; ++p) {
      const double* s = rp.src[static_cast<std::size_t>(p)] + x0 + x;
      const double* w = rp.w[static_cast<std::size_t>(p)];
      const VecD wm = splat(w), w0 = splat(w + 1), wp = splat(w + 2);
      for (int v = 0; v < kVecs; ++v) {
        const VecD sv = load_vec(s + v * kLanes);
        vm[v] = madd(vm[v], wm, sv);
        v0[v] = madd(v0[v], w0, sv);
        vp[v] = madd(vp[v], wp, sv);
      }
    }
    for (int v = 0; v < kVecs; ++v) {
      std::memcpy(am + x + v * kLanes, &vm[v], sizeof(VecD));
      std::memcpy(a0 + x + v * kLanes, &v0[v], sizeof(VecD));
      std::memcpy(ap + x + v * kLanes, &vp[v], sizeof(VecD));
    }
  }
  for (; x + kLanes <= len; x += kLanes) {
    VecD vm = {}, v0 = {}, vp = {};
    for (int p = 0; p < kRowPairs; ++p) {
      const double* w = rp.w[static_cast<std::size_t>(p)];
      const VecD sv = load_vec(rp.src[static_cast<std::size_t>(p)] + x0 + x);
      vm = madd(vm, splat(w), sv);
      v0 = madd(v0, splat(w + 1), sv);
      vp = madd(vp, splat(w + 2), sv);
    }
    std::memcpy(am + x, &vm, sizeof(VecD));
    std::memcpy(a0 + x, &v0, sizeof(VecD));
    std::memcpy(ap + x, &vp, sizeof(VecD));
  }
#endif
  for (; x < len; ++x) {
    double sm = 0.0, s0 = 0.0, sp = 0.0;
    for (int p = 0; p < kRowPairs; ++p) {
      const double* w = rp.w[static_cast<std::size_t>(p)];
      const double sv = rp.src[static_cast<std::size_t>(p)][x0 + x];
      sm = madd(sm, w[0], sv);
      s0 = madd(s0, w[1], sv);
      sp = madd(sp, w[2], sv);
    }
    am[x] = sm;
    a0[x] = s0;
    ap[x] = sp;
  }
}

// One partial sum at a single cell x (halo cells of inner chunk boundaries); tap 0 = wm, 2 = wp.
double partial_sum_at(const RowPairs& rp, int x, int tap) {
  double s = 0.0;
  for (int p = 0; p < kRowPairs; ++p) {
    s = madd(s, rp.w[static_cast<std::size_t>(p)][tap], rp.src[static_cast<std::size_t>(p)][x]);
  }
  return s;
}

// Target rows [row_begin, row_end) of out (rows in layout order: (yaw, z, y)).
void predict_rows(const Lattice& l, const GroupWeights& gw, const double* in, double* out,
                  std::size_t row_begin, std::size_t row_end) {
  const int nx = l.nx(), ny = l.ny(), nz = l.nz();
  // am_buf[1 + i] = A_m[x0 + i] for i in [0, len] (A_m[x1] at len); ap_buf[i] = A_p[x0 - 1 + i]
  // for i in [0, len] (A_p[x0 - 1] at 0).
  alignas(64) double am_buf[kChunk + 2];
  alignas(64) double a0_buf[kChunk];
  alignas(64) double ap_buf[kChunk + 1];
  for (std::size_t row = row_begin; row < row_end; ++row) {
    const int iy = static_cast<int>(row % static_cast<std::size_t>(ny));
    const int iz =
        static_cast<int>((row / static_cast<std::size_t>(ny)) % static_cast<std::size_t>(nz));
    const int iyaw = static_cast<int>(row / (static_cast<std::size_t>(ny) * nz));
    const RowPairs rp = row_pairs(l, gw, in, iy, iz, iyaw);
    double* o = out + row * static_cast<std::size_t>(nx);
    for (int x0 = 0; x0 < nx; x0 += kChunk) {
      const int len = std::min(kChunk, nx - x0);
      partial_sums(rp, x0, len, am_buf + 1, a0_buf, ap_buf + 1);
      // am_buf[1 + i] now holds A_m[x0 + i]; shift the view: A_m[x + 1] = am_buf[2 + i].
      am_buf[1 + len] = x0 + len < nx ? partial_sum_at(rp, x0 + len, 0) : 0.0;
      ap_buf[0] = x0 > 0 ? partial_sum_at(rp, x0 - 1, 2) : 0.0;
      for (int i = 0; i < len; ++i) o[x0 + i] = (a0_buf[i] + am_buf[2 + i]) + ap_buf[i];
      if (x0 == 0) o[0] += am_buf[1];
      if (x0 + len == nx) o[nx - 1] += ap_buf[len];
    }
  }
}

void check_predict_args(const Lattice& lattice, std::span<const double> in, std::span<double> out) {
  check_size(lattice, in.size(), "predict_dense input");
  check_size(lattice, out.size(), "predict_dense output");
  const double* ib = in.data();
  const double* ie = ib + in.size();
  const double* ob = out.data();
  const double* oe = ob + out.size();
  if (!(oe <= ib || ie <= ob)) throw std::invalid_argument("predict_dense: out aliases in");
}

std::size_t row_count(const Lattice& l) {
  return static_cast<std::size_t>(l.ny()) * static_cast<std::size_t>(l.nz()) *
         static_cast<std::size_t>(l.nyaw());
}

}  // namespace

void predict_dense(const Lattice& lattice, const Kernel& kernel, std::span<const double> in,
                   std::span<double> out) {
  check_predict_args(lattice, in, out);
  const GroupWeights gw = group_weights(kernel);
  predict_rows(lattice, gw, in.data(), out.data(), 0, row_count(lattice));
}

struct DensePredictor::Impl {
  Impl(const Lattice& l, int threads) : lattice(l), pool(threads) {}

  // Rows are handed out in blocks from a shared counter rather than split in fixed halves: on
  // a shared machine a worker that is descheduled does fewer rows instead of delaying the
  // step. Which thread computes a row does not change its result (see predict_rows).
  static constexpr std::size_t kRowsPerGrab = 32;

  Lattice lattice;
  detail::WorkerPool pool;
  // The arguments of the running predict() (valid while the pool runs).
  GroupWeights weights{};
  const double* in = nullptr;
  double* out = nullptr;
  std::atomic<std::size_t> next_row{0};

  static void worker(void* ctx, int /*w*/) {
    auto& self = *static_cast<Impl*>(ctx);
    const std::size_t rows = row_count(self.lattice);
    for (;;) {
      const std::size_t begin = self.next_row.fetch_add(kRowsPerGrab, std::memory_order_relaxed);
      if (begin >= rows) return;
      predict_rows(self.lattice, self.weights, self.in, self.out, begin,
                   std::min(rows, begin + kRowsPerGrab));
    }
  }
};

DensePredictor::DensePredictor(const Lattice& lattice, int threads) {
  if (threads < 1) {
    throw std::invalid_argument("DensePredictor: threads = " + std::to_string(threads) +
                                ": must be >= 1");
  }
  impl_ = std::make_unique<Impl>(lattice, threads);
}

DensePredictor::~DensePredictor() = default;
DensePredictor::DensePredictor(DensePredictor&&) noexcept = default;
DensePredictor& DensePredictor::operator=(DensePredictor&&) noexcept = default;

const Lattice& DensePredictor::lattice() const { return impl_->lattice; }
int DensePredictor::threads() const { return impl_->pool.threads(); }

void DensePredictor::predict(const Kernel& kernel, std::span<const double> in,
                             std::span<double> out) {
  check_predict_args(impl_->lattice, in, out);
  impl_->weights = group_weights(kernel);
  impl_->in = in.data();
  impl_->out = out.data();
  impl_->next_row.store(0, std::memory_order_relaxed);
  impl_->pool.run(&Impl::worker, impl_.get());
  impl_->in = nullptr;
  impl_->out = nullptr;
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
