#include "dvpf/bench/torch_peers.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/LU>

namespace dvpf::bench {
namespace {

namespace F = torch::nn::functional;

std::vector<int64_t> shape(const core::Lattice& l) { return {l.nyaw(), l.nz(), l.ny(), l.nx()}; }

// The lattice's one-cell border of a push-form result folded back onto the edge cells along
// dimension dim (size n + 2 -> n).
torch::Tensor fold_border(const torch::Tensor& t, int64_t dim) {
  const int64_t n = t.size(dim) - 2;
  torch::Tensor core = t.narrow(dim, 1, n).clone();
  core.narrow(dim, 0, 1).add_(t.narrow(dim, 0, 1));
  core.narrow(dim, n - 1, 1).add_(t.narrow(dim, n + 1, 1));
  return core;
}

// Per-axis displacements of the lattice points from the observation (yaw wrapped), float64.
std::array<torch::Tensor, 4> axis_deltas(const core::Lattice& l, const core::State4& o) {
  std::array<torch::Tensor, 4> d;
  for (int a = 0; a < 4; ++a) {
    std::vector<double> v(static_cast<std::size_t>(l.bins(a)));
    for (int i = 0; i < l.bins(a); ++i) {
      core::Coord4 c{0, 0, 0, 0};
      c[static_cast<std::size_t>(a)] = i;
      const double diff = l.point(c)[a] - o[a];
      v[static_cast<std::size_t>(i)] = a == 3 ? core::wrap_angle(diff) : diff;
    }
    d[static_cast<std::size_t>(a)] = torch::tensor(v, torch::kFloat64);
  }
  return d;
}

// exp(-(q - qmin) / 2) with the dvpf_core flush (0 where (q - qmin) / 2 >= 600).
torch::Tensor likelihood_ratio(const torch::Tensor& q, double qmin) {
  const torch::Tensor e = 0.5 * (q - qmin);
  return torch::where(e < 600.0, torch::exp(-e), torch::zeros_like(e));
}

}  // namespace

torch::Tensor lattice_view(const core::Lattice& lattice, std::span<double> values) {
  if (values.size() != lattice.size()) throw std::invalid_argument("lattice_view: wrong size");
  return torch::from_blob(values.data(), shape(lattice), torch::kFloat64);
}

torch::Tensor lattice_view(const core::Lattice& lattice, std::span<float> values) {
  if (values.size() != lattice.size()) throw std::invalid_argument("lattice_view: wrong size");
  return torch::from_blob(values.data(), shape(lattice), torch::kFloat32);
}

torch::Tensor predict_dense(const core::Kernel& kernel, const torch::Tensor& b) {
  // Tap order ((dyaw * 3 + dz) * 3 + dy) * 3 + dx: K as [1, 3 (dyaw), 3, 3, 3] is the
  // conv_transpose3d weight [in, out, kD, kH, kW]; out[s + o] += K[o] b[s] (no flip).
  const torch::Tensor w =
      torch::tensor(std::vector<double>(kernel.begin(), kernel.end()), torch::kFloat64)
          .view({1, 3, 3, 3, 3})
          .to(b.scalar_type());
  torch::Tensor y = torch::conv_transpose3d(b.unsqueeze(1), w);  // [nyaw, 3, nz+2, ny+2, nx+2]
  y = fold_border(fold_border(fold_border(y, 2), 3), 4);         // [nyaw, 3, nz, ny, nx]
  // out[yaw] = sum_dyaw y[yaw - dyaw, dyaw + 1] (wrap): roll by +dyaw along the batch.
  return torch::roll(y.select(1, 0), {-1}, {0}) + y.select(1, 1) +
         torch::roll(y.select(1, 2), {1}, {0});
}

bool correct_dense(const core::Lattice& lattice, const core::ObservationModel& model,
                   const core::State4& observation, torch::Tensor& b) {
  const auto d = axis_deltas(lattice, observation);
  const Eigen::Matrix4d p = model.covariance.inverse();
  // d_a broadcast to [nyaw, nz, ny, nx]: x is the last dimension, yaw the first.
  const std::array<torch::Tensor, 4> da{d[0].view({1, 1, 1, -1}), d[1].view({1, 1, -1, 1}),
                                        d[2].view({1, -1, 1, 1}), d[3].view({-1, 1, 1, 1})};
  torch::Tensor q = torch::zeros_like(b);
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      q = q + p(i, j) * (da[static_cast<std::size_t>(i)] * da[static_cast<std::size_t>(j)]);
    }
  }
  const torch::Tensor has_mass = b > 0.0;
  const double qmin =
      torch::where(has_mass, q, torch::full_like(q, std::numeric_limits<double>::infinity()))
          .min()
          .item<double>();
  if (!(std::sqrt(qmin) <= model.gate_sigma)) return false;
  b.mul_(torch::where(has_mass, likelihood_ratio(q, qmin), torch::zeros_like(q)));
  const double inv = 1.0 / b.sum().item<double>();
  b.mul_(inv);
  b.masked_fill_(b < 1e-200, 0.0);
  return true;
}

VISweep::VISweep(const core::Lattice& lattice,
                 const std::array<core::Kernel, core::kNumActions>& kernels, double gamma) {
  (void)lattice;
  std::vector<float> w;
  w.reserve(core::kNumActions * core::kKernelTaps);
  // Output channel a * 3 + (dyaw + 1), weight [dz + 1][dy + 1][dx + 1]: the kernel's own order.
  for (const auto& k : kernels) {
    for (double t : k) w.push_back(static_cast<float>(gamma * t));
  }
  weight_ = torch::tensor(w, torch::kFloat32).view({core::kNumActions * 3, 1, 3, 3, 3});
}

double VISweep::sweep(const torch::Tensor& r, torch::Tensor& v, torch::Tensor* q) {
  // Pull form: y[t] = sum_o w[o] V[clamp(t + o)] (conv3d is a cross-correlation); the clamp is
  // the replicate padding.
  const torch::Tensor vpad =
      F::pad(v.unsqueeze(1), F::PadFuncOptions({1, 1, 1, 1, 1, 1}).mode(torch::kReplicate));
  const torch::Tensor y = torch::conv3d(vpad, weight_);  // [nyaw, 24, nz, ny, nx]
  const auto ya = y.view({y.size(0), core::kNumActions, 3, y.size(2), y.size(3), y.size(4)});
  // Q_a[yaw] = sum_dyaw y_a[yaw + dyaw, dyaw + 1]: roll by -dyaw along yaw.
  const torch::Tensor acc = torch::roll(ya.select(2, 0), {1}, {0}) + ya.select(2, 1) +
                            torch::roll(ya.select(2, 2), {-1}, {0});  // [nyaw, 8, nz, ny, nx]
  const torch::Tensor qa = r + acc.transpose(0, 1);                   // [8, nyaw, nz, ny, nx]
  const torch::Tensor vn = std::get<0>(qa.max(0));
  const double residual = (vn - v).abs().max().item<double>();
  v = vn;
  if (q != nullptr) *q = qa;
  return residual;
}

SparseFilter::SparseFilter(const core::Lattice& lattice, const core::BeliefFilter::Options& options)
    : lattice_(lattice), options_(options) {
  const Eigen::Matrix4d p = options.observation.covariance.inverse();
  precision_ = torch::empty({4, 4}, torch::kFloat64);
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) precision_[i][j] = p(i, j);
  }
  std::vector<int64_t> off;
  for (int k = 0; k < core::kKernelTaps; ++k) {
    for (int a : core::tap_offset(k)) off.push_back(a);
  }
  offsets_ = torch::tensor(off, torch::kInt64).view({core::kKernelTaps, 4});
  scratch_ = torch::zeros({static_cast<int64_t>(lattice.size())}, torch::kFloat64);
}

void SparseFilter::reset(const core::SparseBelief& belief) {
  index_ =
      torch::tensor(std::vector<int64_t>(belief.index.begin(), belief.index.end()), torch::kInt64);
  prob_ = torch::tensor(belief.prob, torch::kFloat64);
}

void SparseFilter::predict(const core::Kernel& kernel) {
  const int64_t nx = lattice_.nx(), ny = lattice_.ny(), nz = lattice_.nz(), nyaw = lattice_.nyaw();
  const torch::Tensor w =
      torch::tensor(std::vector<double>(kernel.begin(), kernel.end()), torch::kFloat64);
  const torch::Tensor taps = torch::nonzero(w > 0.0).squeeze(1);  // the filter's nonzero taps
  const torch::Tensor off = offsets_.index_select(0, taps);       // [T, 4]
  // Coordinates of the support [S, 1] + offsets [1, T]: fold (clamp) x, y, z, wrap yaw.
  const torch::Tensor ix = (index_ % nx).unsqueeze(1);
  const torch::Tensor iy = (index_.div(nx, "floor") % ny).unsqueeze(1);
  const torch::Tensor iz = (index_.div(nx * ny, "floor") % nz).unsqueeze(1);
  const torch::Tensor iyaw = index_.div(nx * ny * nz, "floor").unsqueeze(1);
  const torch::Tensor tx = (ix + off.select(1, 0).unsqueeze(0)).clamp(0, nx - 1);
  const torch::Tensor ty = (iy + off.select(1, 1).unsqueeze(0)).clamp(0, ny - 1);
  const torch::Tensor tz = (iz + off.select(1, 2).unsqueeze(0)).clamp(0, nz - 1);
  const torch::Tensor tyaw = (iyaw + off.select(1, 3).unsqueeze(0) + nyaw) % nyaw;
  const torch::Tensor target = ((tyaw * nz + tz) * ny + ty) * nx + tx;  // [S, T]
  const torch::Tensor values = prob_.unsqueeze(1) * w.index_select(0, taps).unsqueeze(0);
  scratch_.index_add_(0, target.flatten(), values.flatten());
  index_ = torch::nonzero(scratch_).squeeze(1);  // ascending
  prob_ = scratch_.index_select(0, index_);
  scratch_.index_fill_(0, index_, 0.0);
}

bool SparseFilter::correct(const core::State4& observation) {
  const int64_t nx = lattice_.nx(), ny = lattice_.ny(), nz = lattice_.nz();
  const auto d = axis_deltas(lattice_, observation);
  const torch::Tensor c =
      torch::stack({index_ % nx, index_.div(nx, "floor") % ny, index_.div(nx * ny, "floor") % nz,
                    index_.div(nx * ny * nz, "floor")},
                   1);  // [S, 4]
  const torch::Tensor dv =
      torch::stack({d[0].index_select(0, c.select(1, 0)), d[1].index_select(0, c.select(1, 1)),
                    d[2].index_select(0, c.select(1, 2)), d[3].index_select(0, c.select(1, 3))},
                   1);                                          // [S, 4]
  const torch::Tensor q = (dv.matmul(precision_) * dv).sum(1);  // [S]
  const double qmin = q.min().item<double>();
  if (!(std::sqrt(qmin) <= options_.observation.gate_sigma)) return false;
  torch::Tensor p = prob_ * likelihood_ratio(q, qmin);
  p = p / p.sum();
  const torch::Tensor keep = p > options_.prune_threshold;
  index_ = index_.masked_select(keep);
  p = p.masked_select(keep);
  prob_ = p / p.sum();
  return true;
}

core::SparseBelief SparseFilter::belief() const {
  core::SparseBelief b;
  const torch::Tensor i = index_.contiguous();
  const torch::Tensor p = prob_.contiguous();
  for (int64_t k = 0; k < i.size(0); ++k) {
    b.index.push_back(static_cast<std::uint32_t>(i[k].item<int64_t>()));
    b.prob.push_back(p[k].item<double>());
  }
  return b;
}

}  // namespace dvpf::bench
