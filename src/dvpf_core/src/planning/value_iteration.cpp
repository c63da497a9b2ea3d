#include "dvpf/core/value_iteration.hpp"

#include "../worker_pool.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <iterator>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace dvpf::core {
namespace {

// Width of one x block of the sweep (floats). 16 floats = one AVX-512 or two AVX2 registers.
constexpr int kBlock = 16;
// 27 groups of 3 x-taps: group g = ((dyaw + 1) * 3 + (dz + 1)) * 3 + (dy + 1).
constexpr int kGroups = 27;

inline float fmadd(float a, float b, float c) {
#ifdef __FMA__
  return std::fma(a, b, c);
#else
  return a * b + c;
#endif
}

// acc[a][x] = sum over groups g of w_g[a][0] p_g[x] + w_g[a][1] p_g[x + 1] + w_g[a][2] p_g[x + 2]
// with p_g = src[g] + xb, for one block of kBlock x values and all 8 actions. The sum runs over
// groups in a fixed order, so the result does not depend on the thread that computes it.
// Every variant below adds in the same order (see SweepKernel on contraction).
void accumulate_block_scalar(const float* const* src, const float* const* wsrc, std::size_t ngroups,
                             std::size_t xb, float (&acc)[kNumActions][kBlock]) {
  for (auto& row : acc) std::fill(std::begin(row), std::end(row), 0.0f);
  for (std::size_t gi = 0; gi < ngroups; ++gi) {
    const float* p = src[gi] + xb;
    const float* w = wsrc[gi];
    for (int a = 0; a < kNumActions; ++a) {
      const float wm = w[3 * a], w0 = w[3 * a + 1], wp = w[3 * a + 2];
      float* acc_a = acc[a];
      for (int x = 0; x < kBlock; ++x) {
        acc_a[x] = ((acc_a[x] + wm * p[x]) + w0 * p[x + 1]) + wp * p[x + 2];
      }
    }
  }
}

#if defined(__GNUC__)
// GCC/Clang vector extensions: one 16-float vector per action (one zmm with AVX-512, two ymm
// with AVX2). Inlined into each instruction-set variant, which compiles it for its own ISA.
typedef float Vec16 __attribute__((vector_size(64)));
// Loads through an out-parameter: a 64-byte vector returned by value has no AVX2 register
// ABI (GCC's -Wpsabi, an error here) on machines without AVX-512.
[[gnu::always_inline]] inline void load16(Vec16& v, const float* p) {
  std::memcpy(&v, p, sizeof v);
}
[[gnu::always_inline]] inline void accumulate_block_vector(const float* const* src,
                                                           const float* const* wsrc,
                                                           std::size_t ngroups, std::size_t xb,
                                                           float (&out)[kNumActions][kBlock]) {
  static_assert(kBlock == 16);
  Vec16 acc[kNumActions] = {};
  for (std::size_t gi = 0; gi < ngroups; ++gi) {
    const float* p = src[gi] + xb;
    const float* w = wsrc[gi];
    Vec16 pm, p0, pp;
    load16(pm, p);
    load16(p0, p + 1);
    load16(pp, p + 2);
    for (int a = 0; a < kNumActions; ++a) {
      // Same association as the scalar path: ((acc + wm pm) + w0 p0) + wp pp.
      acc[a] = acc[a] + w[3 * a] * pm;
      acc[a] = acc[a] + w[3 * a + 1] * p0;
      acc[a] = acc[a] + w[3 * a + 2] * pp;
    }
  }
  std::memcpy(out, acc, sizeof out);
}
#endif

// The variants this build has. The build's own (-march) is always there; on x86-64 a build
// for a baseline without AVX-512 (the images' x86-64-v3) or without AVX2 also carries those
// variants, chosen at run time from the CPU (measured: -march=x86-64-v3 without the AVX-512
// variant made the dense sweep 3.1-4.1x slower on an AVX-512 host; src/dvpf_bench/scripts/
// march_cost.sh).
void accumulate_block_build(const float* const* src, const float* const* wsrc, std::size_t ngroups,
                            std::size_t xb, float (&acc)[kNumActions][kBlock]) {
#if defined(__GNUC__) && (defined(__AVX512F__) || defined(__AVX2__))
  accumulate_block_vector(src, wsrc, ngroups, xb, acc);
#else
  accumulate_block_scalar(src, wsrc, ngroups, xb, acc);
#endif
}
#if defined(__GNUC__) && defined(__x86_64__) && !defined(__AVX512F__)
#define DVPF_VI_AVX512_VARIANT 1
[[gnu::target("avx512f")]] void accumulate_block_avx512(const float* const* src,
                                                        const float* const* wsrc,
                                                        std::size_t ngroups, std::size_t xb,
                                                        float (&acc)[kNumActions][kBlock]) {
  accumulate_block_vector(src, wsrc, ngroups, xb, acc);
}
#endif
#if defined(__GNUC__) && defined(__x86_64__) && !defined(__AVX2__)
#define DVPF_VI_AVX2_VARIANT 1
[[gnu::target("avx2")]] void accumulate_block_avx2(const float* const* src,
                                                   const float* const* wsrc, std::size_t ngroups,
                                                   std::size_t xb,
                                                   float (&acc)[kNumActions][kBlock]) {
  accumulate_block_vector(src, wsrc, ngroups, xb, acc);
}
#endif

using AccumulateBlock = void (*)(const float* const*, const float* const*, std::size_t, std::size_t,
                                 float (&)[kNumActions][kBlock]);

// The variant for a choice; nullptr when this build or this CPU does not have it.
AccumulateBlock variant(SweepKernel k) {
  switch (k) {
    case SweepKernel::kScalar:
      return accumulate_block_scalar;
    case SweepKernel::kBuild:
      return accumulate_block_build;
    case SweepKernel::kAvx512:
#if defined(__AVX512F__)
      return accumulate_block_build;
#elif defined(DVPF_VI_AVX512_VARIANT)
      return __builtin_cpu_supports("avx512f") ? accumulate_block_avx512 : nullptr;
#else
      return nullptr;
#endif
    case SweepKernel::kAvx2:
#if defined(__AVX2__) && !defined(__AVX512F__)
      return accumulate_block_build;  // this build's own variant is the AVX2 one
#elif defined(DVPF_VI_AVX2_VARIANT)
      return __builtin_cpu_supports("avx2") ? accumulate_block_avx2 : nullptr;
#else
      return nullptr;  // an AVX-512 build has no AVX2-only variant
#endif
    case SweepKernel::kAuto:
      if (AccumulateBlock f = variant(SweepKernel::kAvx512)) return f;
      if (AccumulateBlock f = variant(SweepKernel::kAvx2)) return f;
      return accumulate_block_build;
  }
  return nullptr;
}

void validate(const ValueIterationOptions& o) {
  const auto fail = [](const char* field, double value, const char* want) {
    std::ostringstream os;
    os << "ValueIterationOptions." << field << " = " << value << ": must be " << want;
    throw std::invalid_argument(os.str());
  };
  if (!(o.gamma >= 0.0 && o.gamma < 1.0)) fail("gamma", o.gamma, "in [0, 1)");
  if (!(o.tolerance >= 0.0) || !std::isfinite(o.tolerance))
    fail("tolerance", o.tolerance, "finite and >= 0");
  if (o.max_iterations < 1) fail("max_iterations", o.max_iterations, ">= 1");
  if (o.threads < 1) fail("threads", o.threads, ">= 1");
  if (!(o.tap_tolerance >= 0.0 && o.tap_tolerance <= 1.0 / kKernelTaps))
    fail("tap_tolerance", o.tap_tolerance, "in [0, 1/81]");
  if (!(o.soft_temperature >= 0.0) || !std::isfinite(o.soft_temperature))
    fail("soft_temperature", o.soft_temperature, "finite and >= 0");
  if (variant(o.kernel) == nullptr) {
    std::ostringstream os;
    os << "ValueIterationOptions.kernel = " << to_string(o.kernel)
       << ": not available in this build on this CPU (use auto)";
    throw std::invalid_argument(os.str());
  }
}

}  // namespace

std::string_view to_string(SweepKernel kernel) {
  switch (kernel) {
    case SweepKernel::kAuto:
      return "auto";
    case SweepKernel::kBuild:
      return "build";
    case SweepKernel::kScalar:
      return "scalar";
    case SweepKernel::kAvx2:
      return "avx2";
    case SweepKernel::kAvx512:
      return "avx512";
  }
  return "unknown";
}

bool sweep_kernel_available(SweepKernel kernel) { return variant(kernel) != nullptr; }

struct ValueIteration::Impl {
  Impl(const Lattice& l, const ValueIterationOptions& o)
      : lattice(l), options(o), accumulate_block(variant(o.kernel)), pool(o.threads) {}

  Lattice lattice;
  ValueIterationOptions options;
  AccumulateBlock accumulate_block;  // the sweep kernel's variant (never null: validated)
  std::array<Kernel, kNumActions> kernels{};
  // Gamma-scaled float weights: weights[g][a][dx + 1].
  std::array<std::array<std::array<float, 3>, kNumActions>, kGroups> weights{};
  std::vector<int> active;  // groups with a nonzero tap for some action

  std::size_t n = 0;
  int nx = 0, ny = 0, nz = 0, nyaw = 0;
  int nxr = 0;             // nx rounded up to kBlock
  std::size_t stride = 0;  // padded row stride (floats)
  std::vector<float> r, q, v;
  // Padded copies of V, one row per (y, z, yaw): pad[0] = V[0], pad[1 + x] = V[x],
  // pad[1 + x] = V[nx - 1] for x >= nx (the clamp at the x edges, as loads).
  std::array<std::vector<float>, 2> vpad;
  int cur = 0;
  std::vector<double> worker_residual;
  detail::WorkerPool pool;

  void init_storage() {
    n = lattice.size();
    nx = lattice.nx();
    ny = lattice.ny();
    nz = lattice.nz();
    nyaw = lattice.nyaw();
    nxr = (nx + kBlock - 1) / kBlock * kBlock;
    stride = static_cast<std::size_t>(nxr + kBlock);
    r.assign(kNumActions * n, 0.0f);
    q.assign(kNumActions * n, 0.0f);
    v.assign(n, 0.0f);
    const std::size_t rows = static_cast<std::size_t>(ny) * nz * nyaw;
    vpad[0].assign(rows * stride, 0.0f);
    vpad[1].assign(rows * stride, 0.0f);
    worker_residual.assign(static_cast<std::size_t>(options.threads), 0.0);
  }

  void write_padded_row(float* pad, const float* row) const {
    pad[0] = row[0];
    for (int x = 0; x < nx; ++x) pad[1 + x] = row[x];
    for (int x = nx; x <= nxr; ++x) pad[1 + x] = row[nx - 1];
  }

  void load_value_into_pad() {
    const std::size_t rows = static_cast<std::size_t>(ny) * nz * nyaw;
    for (std::size_t row = 0; row < rows; ++row) {
      write_padded_row(vpad[static_cast<std::size_t>(cur)].data() + row * stride,
                       v.data() + row * static_cast<std::size_t>(nx));
    }
  }

  void set_model(const TransitionModel& model) {
    const double tol = options.tap_tolerance;
    for (int a = 0; a < kNumActions; ++a) {
      Kernel k = model.kernel(a);
      double sum = 0.0;
      for (double& t : k) {
        if (t < tol || t <= 0.0) t = 0.0;
        sum += t;
      }
      if (sum <= 0.0) throw std::invalid_argument("ValueIteration: a kernel has no mass left");
      for (double& t : k) t /= sum;
      kernels[static_cast<std::size_t>(a)] = k;
    }
    active.clear();
    for (int g = 0; g < kGroups; ++g) {
      const int dy = g % 3 - 1, dz = (g / 3) % 3 - 1, dyaw = g / 9 - 1;
      bool any = false;
      for (int a = 0; a < kNumActions; ++a) {
        for (int dx = -1; dx <= 1; ++dx) {
          const double t = kernels[static_cast<std::size_t>(a)]
                                  [static_cast<std::size_t>(tap_index(dx, dy, dz, dyaw))];
          weights[static_cast<std::size_t>(g)][static_cast<std::size_t>(a)]
                 [static_cast<std::size_t>(dx + 1)] = static_cast<float>(options.gamma * t);
          any = any || t > 0.0;
        }
      }
      if (any) active.push_back(g);
    }
  }

  // Sweeps the (yaw, z) slabs [slab_begin, slab_end); returns max |V_new - V_old| there.
  double sweep_slabs(int slab_begin, int slab_end) {
    const float* vin = vpad[static_cast<std::size_t>(cur)].data();
    float* vout = vpad[static_cast<std::size_t>(1 - cur)].data();
    const std::size_t ngroups = active.size();
    std::array<const float*, kGroups> src{};
    std::array<const float*, kGroups> wsrc{};
    for (std::size_t gi = 0; gi < ngroups; ++gi) {
      wsrc[gi] = weights[static_cast<std::size_t>(active[gi])][0].data();
    }
    double residual = 0.0;
    const bool build_kernel = accumulate_block == &accumulate_block_build;
    const auto soft = static_cast<float>(options.soft_temperature);
    for (int slab = slab_begin; slab < slab_end; ++slab) {
      const int iyaw = slab / nz;
      const int iz = slab % nz;
      for (int iy = 0; iy < ny; ++iy) {
        const std::size_t row = static_cast<std::size_t>(slab) * ny + static_cast<std::size_t>(iy);
        for (std::size_t gi = 0; gi < ngroups; ++gi) {
          const int g = active[gi];
          const int dy = g % 3 - 1, dz = (g / 3) % 3 - 1, dyaw = g / 9 - 1;
          const int sy = std::clamp(iy + dy, 0, ny - 1);
          const int sz = std::clamp(iz + dz, 0, nz - 1);
          int syaw = iyaw + dyaw;
          syaw = syaw < 0 ? syaw + nyaw : (syaw >= nyaw ? syaw - nyaw : syaw);
          const std::size_t srow =
              (static_cast<std::size_t>(syaw) * nz + static_cast<std::size_t>(sz)) * ny +
              static_cast<std::size_t>(sy);
          src[gi] = vin + srow * stride;
        }
        float* pad_out = vout + row * stride;
        const std::size_t base = row * static_cast<std::size_t>(nx);
        for (int xb = 0; xb < nxr; xb += kBlock) {
          alignas(64) float acc[kNumActions][kBlock];
          if (build_kernel) {  // inlined: the default (-march=native) build pays no call
            accumulate_block_build(src.data(), wsrc.data(), ngroups, static_cast<std::size_t>(xb),
                                   acc);
          } else {
            accumulate_block(src.data(), wsrc.data(), ngroups, static_cast<std::size_t>(xb), acc);
          }
          const int count = std::min(kBlock, nx - xb);
          alignas(64) float vmax[kBlock];
          for (int x = 0; x < kBlock; ++x) vmax[x] = -std::numeric_limits<float>::infinity();
          for (int a = 0; a < kNumActions; ++a) {
            const std::size_t off =
                static_cast<std::size_t>(a) * n + base + static_cast<std::size_t>(xb);
            const float* __restrict ra = r.data() + off;
            float* __restrict qa = q.data() + off;
            for (int x = 0; x < count; ++x) {
              const float qv = ra[x] + acc[a][x];
              qa[x] = qv;
              vmax[x] = std::max(vmax[x], qv);
            }
          }
          if (soft > 0.0f) {
            // V = m + tau log sum_a exp((Q_a - m) / tau), m = max_a Q_a (no overflow).
            const float inv = 1.0f / soft;
            for (int x = 0; x < count; ++x) {
              float sum = 0.0f;
              for (int a = 0; a < kNumActions; ++a) {
                const float qv =
                    q[static_cast<std::size_t>(a) * n + base + static_cast<std::size_t>(xb + x)];
                sum += std::exp((qv - vmax[x]) * inv);
              }
              vmax[x] += soft * std::log(sum);
            }
          }
          float* __restrict vrow = v.data() + base + static_cast<std::size_t>(xb);
          for (int x = 0; x < count; ++x) {
            residual = std::max(residual, static_cast<double>(std::abs(vmax[x] - vrow[x])));
            vrow[x] = vmax[x];
            pad_out[1 + xb + x] = vmax[x];
          }
        }
        pad_out[0] = pad_out[1];
        for (int x = nx; x <= nxr; ++x) pad_out[1 + x] = pad_out[nx];
      }
    }
    return residual;
  }

  // Adjoint: action-major padded copies of w (one row of stride floats per (y, z, yaw) and
  // action: wpad[1 + x] = w[x], zero outside), written by adjoint() before the workers run.
  std::vector<float> wpad;
  float* adj_out = nullptr;

  void write_w_pad(std::span<const float> w) {
    const std::size_t rows = static_cast<std::size_t>(ny) * nz * nyaw;
    if (wpad.size() != kNumActions * rows * stride) wpad.assign(kNumActions * rows * stride, 0.0f);
    for (int a = 0; a < kNumActions; ++a) {
      for (std::size_t row = 0; row < rows; ++row) {
        float* pad = wpad.data() + (static_cast<std::size_t>(a) * rows + row) * stride;
        const float* src = w.data() + static_cast<std::size_t>(a) * n + row * nx;
        pad[0] = 0.0f;
        std::copy(src, src + nx, pad + 1);
        std::fill(pad + 1 + nx, pad + stride, 0.0f);
      }
    }
  }

  // Source coordinates s with clamp(s + d) = t on an axis of n cells (at most two).
  static int sources(int t, int d, int count, int (&out)[2]) {
    int k = 0;
    if (t - d >= 0 && t - d < count) out[k++] = t - d;
    if ((t == 0 && d == -1) || (t == count - 1 && d == 1)) {
      if (k == 0 || out[0] != t) out[k++] = t;
    }
    return k;
  }

  // out(t) for the target rows of the (yaw, z) slabs [slab_begin, slab_end): a pull over the
  // sources of every target (the transpose of the sweep's pull), so workers never share a row.
  void adjoint_slabs(int slab_begin, int slab_end) {
    const std::size_t rows = static_cast<std::size_t>(ny) * nz * nyaw;
    for (int slab = slab_begin; slab < slab_end; ++slab) {
      const int iyaw = slab / nz;
      const int iz = slab % nz;
      for (int iy = 0; iy < ny; ++iy) {
        float* out =
            adj_out + (static_cast<std::size_t>(slab) * ny + static_cast<std::size_t>(iy)) *
                          static_cast<std::size_t>(nx);
        std::fill(out, out + nx, 0.0f);
        for (const int g : active) {
          const int dy = g % 3 - 1, dz = (g / 3) % 3 - 1, dyaw = g / 9 - 1;
          int sy[2], sz[2];
          const int ky = sources(iy, dy, ny, sy);
          const int kz = sources(iz, dz, nz, sz);
          int syaw = iyaw - dyaw;
          syaw = syaw < 0 ? syaw + nyaw : (syaw >= nyaw ? syaw - nyaw : syaw);
          for (int a = 0; a < kNumActions; ++a) {
            const auto& w = weights[static_cast<std::size_t>(g)][static_cast<std::size_t>(a)];
            const float wm = w[0], w0 = w[1], wp = w[2];  // dx = -1, 0, +1
            if (wm == 0.0f && w0 == 0.0f && wp == 0.0f) continue;
            for (int jz = 0; jz < kz; ++jz) {
              for (int jy = 0; jy < ky; ++jy) {
                const std::size_t srow =
                    (static_cast<std::size_t>(syaw) * nz + static_cast<std::size_t>(sz[jz])) * ny +
                    static_cast<std::size_t>(sy[jy]);
                const float* p = wpad.data() + (static_cast<std::size_t>(a) * rows + srow) * stride;
                // Target x receives w(x - dx): dx = -1 from p[x + 2], 0 from p[x + 1], +1 from
                // p[x] (zero padding outside the row).
                for (int x = 0; x < nx; ++x) {
                  out[x] = fmadd(wp, p[x], fmadd(w0, p[x + 1], fmadd(wm, p[x + 2], out[x])));
                }
                // The clamp folds the outward taps of the edge cells back onto themselves.
                out[0] = fmadd(wm, p[1], out[0]);
                out[nx - 1] = fmadd(wp, p[nx], out[nx - 1]);
              }
            }
          }
        }
      }
    }
  }

  static void adjoint_worker(void* ctx, int worker) {
    auto& self = *static_cast<Impl*>(ctx);
    const int slabs = self.nz * self.nyaw;
    const int threads = self.pool.threads();
    const int begin = static_cast<int>(static_cast<long long>(slabs) * worker / threads);
    const int end = static_cast<int>(static_cast<long long>(slabs) * (worker + 1) / threads);
    self.adjoint_slabs(begin, end);
  }

  static void sweep_worker(void* ctx, int worker) {
    auto& self = *static_cast<Impl*>(ctx);
    const int slabs = self.nz * self.nyaw;
    const int threads = self.pool.threads();
    const int begin = static_cast<int>(static_cast<long long>(slabs) * worker / threads);
    const int end = static_cast<int>(static_cast<long long>(slabs) * (worker + 1) / threads);
    self.worker_residual[static_cast<std::size_t>(worker)] = self.sweep_slabs(begin, end);
  }

  double sweep() {
    pool.run(&Impl::sweep_worker, this);
    cur = 1 - cur;
    double residual = 0.0;
    for (double rw : worker_residual) residual = std::max(residual, rw);
    return residual;
  }
};

ValueIteration::ValueIteration(const Lattice& lattice, const TransitionModel& model,
                               const ValueIterationOptions& options) {
  validate(options);
  impl_ = std::make_unique<Impl>(lattice, options);
  impl_->init_storage();
  impl_->set_model(model);
  r_ = impl_->r.data();
  q_ = impl_->q.data();
  n_ = impl_->n;
}

ValueIteration::~ValueIteration() = default;
ValueIteration::ValueIteration(ValueIteration&&) noexcept = default;
ValueIteration& ValueIteration::operator=(ValueIteration&&) noexcept = default;

const Lattice& ValueIteration::lattice() const { return impl_->lattice; }
const ValueIterationOptions& ValueIteration::options() const { return impl_->options; }

void ValueIteration::set_model(const TransitionModel& model) { impl_->set_model(model); }
const Kernel& ValueIteration::effective_kernel(int action) const {
  if (action < 0 || action >= kNumActions)
    throw std::invalid_argument("ValueIteration::effective_kernel: action " +
                                std::to_string(action) + " out of range");
  return impl_->kernels[static_cast<std::size_t>(action)];
}
int ValueIteration::active_tap_groups() const { return static_cast<int>(impl_->active.size()); }

std::span<float> ValueIteration::reward() { return impl_->r; }
std::span<const float> ValueIteration::reward() const { return impl_->r; }
std::span<const float> ValueIteration::reward(int action) const {
  if (action < 0 || action >= kNumActions)
    throw std::invalid_argument("ValueIteration::reward: action " + std::to_string(action) +
                                " out of range");
  return std::span<const float>(impl_->r).subspan(static_cast<std::size_t>(action) * n_, n_);
}
std::span<const float> ValueIteration::q() const { return impl_->q; }
std::span<const float> ValueIteration::q(int action) const {
  if (action < 0 || action >= kNumActions)
    throw std::invalid_argument("ValueIteration::q: action " + std::to_string(action) +
                                " out of range");
  return std::span<const float>(impl_->q).subspan(static_cast<std::size_t>(action) * n_, n_);
}
std::span<const float> ValueIteration::value() const { return impl_->v; }

void ValueIteration::set_value(std::span<const float> value) {
  if (value.size() != n_) {
    throw std::invalid_argument("ValueIteration::set_value: size " + std::to_string(value.size()) +
                                " != lattice size " + std::to_string(n_));
  }
  for (std::size_t i = 0; i < value.size(); ++i) {
    if (!std::isfinite(value[i]))
      throw std::invalid_argument("ValueIteration::set_value: non-finite value at cell " +
                                  std::to_string(i));
  }
  std::copy(value.begin(), value.end(), impl_->v.begin());
  impl_->load_value_into_pad();
}

void ValueIteration::reset() {
  std::fill(impl_->r.begin(), impl_->r.end(), 0.0f);
  std::fill(impl_->q.begin(), impl_->q.end(), 0.0f);
  std::fill(impl_->v.begin(), impl_->v.end(), 0.0f);
  impl_->load_value_into_pad();
}

double ValueIteration::sweep() { return impl_->sweep(); }

void ValueIteration::adjoint(std::span<const float> w, std::span<float> out) {
  if (w.size() != kNumActions * n_ || out.size() != n_) {
    throw std::invalid_argument("ValueIteration::adjoint: w has " + std::to_string(w.size()) +
                                " entries (want " + std::to_string(kNumActions * n_) + "), out " +
                                std::to_string(out.size()) + " (want " + std::to_string(n_) + ")");
  }
  impl_->write_w_pad(w);
  impl_->adj_out = out.data();
  impl_->pool.run(&Impl::adjoint_worker, impl_.get());
  impl_->adj_out = nullptr;
}

ValueIteration::SolveResult ValueIteration::solve() { return solve(impl_->options.max_iterations); }

ValueIteration::SolveResult ValueIteration::solve(int max_iterations) {
  if (max_iterations < 1)
    throw std::invalid_argument("ValueIteration::solve: max_iterations " +
                                std::to_string(max_iterations) + " < 1");
  SolveResult result;
  while (result.iterations < max_iterations) {
    result.residual = sweep();
    ++result.iterations;
    if (result.residual <= impl_->options.tolerance) {
      result.converged = true;
      break;
    }
  }
  return result;
}

}  // namespace dvpf::core
