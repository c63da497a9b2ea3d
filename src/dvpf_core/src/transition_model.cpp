#include "dvpf/core/transition_model.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>
#include <stdexcept>

namespace dvpf::core {

TransitionModel::TransitionModel() {
  for (int j = 0; j < kNumActions; ++j) refresh(j);
}

TransitionModel TransitionModel::random(std::uint64_t seed, double stddev) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, stddev);
  TransitionModel m;
  for (auto& l : m.logits_) {
    for (double& v : l) v = normal(rng);
  }
  for (int j = 0; j < kNumActions; ++j) m.refresh(j);
  return m;
}

TransitionModel TransitionModel::from_logits(const std::array<Kernel, kNumActions>& logits) {
  TransitionModel m;
  for (int j = 0; j < kNumActions; ++j) m.set_logits(j, logits[static_cast<std::size_t>(j)]);
  return m;
}

TransitionModel TransitionModel::from_kernels(const std::array<Kernel, kNumActions>& kernels) {
  std::array<Kernel, kNumActions> logits{};
  for (int j = 0; j < kNumActions; ++j) {
    const Kernel& k = kernels[static_cast<std::size_t>(j)];
    double sum = 0.0;
    for (int t = 0; t < kKernelTaps; ++t) {
      const double v = k[static_cast<std::size_t>(t)];
      if (!std::isfinite(v) || v < 0.0) {
        std::ostringstream err;
        err << "transition kernel " << kActionNames[static_cast<std::size_t>(j)] << " tap " << t
            << " must be finite and >= 0 (got " << v << ")";
        throw std::invalid_argument(err.str());
      }
      sum += v;
      logits[static_cast<std::size_t>(j)][static_cast<std::size_t>(t)] =
          std::log(std::max(v, 1e-30));
    }
    if (std::abs(sum - 1.0) > 1e-6) {
      std::ostringstream err;
      err << "transition kernel " << kActionNames[static_cast<std::size_t>(j)]
          << " must sum to 1 (sum = " << sum << ")";
      throw std::invalid_argument(err.str());
    }
  }
  return from_logits(logits);
}

void TransitionModel::set_logits(int action, const Kernel& logits) {
  if (action < 0 || action >= kNumActions) {
    throw std::invalid_argument("TransitionModel::set_logits: action " + std::to_string(action) +
                                " out of range");
  }
  for (int t = 0; t < kKernelTaps; ++t) {
    if (!std::isfinite(logits[static_cast<std::size_t>(t)])) {
      std::ostringstream err;
      err << "transition logits of " << kActionNames[static_cast<std::size_t>(action)] << " tap "
          << t << " are not finite";
      throw std::invalid_argument(err.str());
    }
  }
  logits_[static_cast<std::size_t>(action)] = logits;
  refresh(action);
}

void TransitionModel::refresh(int action) {
  const Kernel& l = logits_[static_cast<std::size_t>(action)];
  Kernel& k = kernels_[static_cast<std::size_t>(action)];
  double mx = l[0];
  for (double v : l) mx = std::max(mx, v);
  double sum = 0.0;
  for (int t = 0; t < kKernelTaps; ++t) {
    k[static_cast<std::size_t>(t)] = std::exp(l[static_cast<std::size_t>(t)] - mx);
    sum += k[static_cast<std::size_t>(t)];
  }
  for (double& v : k) v /= sum;
}

Kernel TransitionModel::blend(const Beta& beta) const {
  Kernel out{};
  for (int j = 0; j < kNumActions; ++j) {
    const double b = beta[static_cast<std::size_t>(j)];
    if (b == 0.0) continue;
    const Kernel& k = kernels_[static_cast<std::size_t>(j)];
    for (int t = 0; t < kKernelTaps; ++t) {
      out[static_cast<std::size_t>(t)] += b * k[static_cast<std::size_t>(t)];
    }
  }
  return out;
}

Eigen::Vector4d expected_offset_cells(const Kernel& kernel) {
  Eigen::Vector4d e = Eigen::Vector4d::Zero();
  for (int t = 0; t < kKernelTaps; ++t) {
    const auto o = tap_offset(t);
    for (int a = 0; a < 4; ++a) {
      e[a] += kernel[static_cast<std::size_t>(t)] * o[static_cast<std::size_t>(a)];
    }
  }
  return e;
}

Eigen::Vector4d TransitionModel::expected_offset_cells(int action) const {
  return core::expected_offset_cells(kernel(action));
}

Eigen::Vector4d TransitionModel::expected_offset_cells(const Beta& beta) const {
  return core::expected_offset_cells(blend(beta));
}

void TransitionModel::kernel_grad_to_logit_grad(const std::array<Kernel, kNumActions>& dkernel,
                                                std::array<Kernel, kNumActions>& dlogits) const {
  for (std::size_t j = 0; j < kNumActions; ++j) {
    const Kernel& p = kernels_[j];
    const Kernel& g = dkernel[j];
    double dot = 0.0;
    for (std::size_t t = 0; t < kKernelTaps; ++t) dot += p[t] * g[t];
    for (std::size_t t = 0; t < kKernelTaps; ++t) dlogits[j][t] = p[t] * (g[t] - dot);
  }
}

}  // namespace dvpf::core
