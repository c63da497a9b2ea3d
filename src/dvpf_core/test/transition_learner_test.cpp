#include "dvpf/core/transition_learner.hpp"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "test_util.hpp"

namespace dvpf::core {
namespace {

using testing::axis_kernels;
using testing::random_beta;
using testing::test_spec;

// Tests the analytic gradient of the belief loss (through blend and softmax), with and without
// the first-moment term, against central finite differences on the logits.
TEST(TransitionLoss, GradientMatchesFiniteDifferences) {
  const Lattice l(test_spec(6, 6, 5, 6));
  std::mt19937_64 rng(9);
  TransitionModel model = TransitionModel::random(4, 0.7);
  for (const double moment_weight : {0.0, 3.0}) {
    TransitionLoss loss(l, moment_weight);
    for (int trial = 0; trial < 3; ++trial) {
      // Near an edge on one trial, so the fold is exercised.
      const State4 from =
          trial == 0 ? State4(0.02, 0.26, 0.13, 3.0) : State4(0.23, 0.31, 0.2, -1.0);
      const TransitionSample s =
          TransitionSample::make(l, from, random_beta(rng), from + State4(-0.07, -0.04, 0.02, 0.3));
      std::array<Kernel, kNumActions> dk{};
      loss.evaluate(model, s, &dk);
      std::array<Kernel, kNumActions> dlogit{};
      model.kernel_grad_to_logit_grad(dk, dlogit);
      constexpr double h = 1e-6;
      for (int j = 0; j < kNumActions; ++j) {
        for (int t = 0; t < kKernelTaps; t += 7) {
          Kernel lp = model.logits(j);
          Kernel lm = lp;
          lp[static_cast<std::size_t>(t)] += h;
          lm[static_cast<std::size_t>(t)] -= h;
          TransitionModel mp = model, mm = model;
          mp.set_logits(j, lp);
          mm.set_logits(j, lm);
          const double fd =
              (loss.evaluate(mp, s, nullptr) - loss.evaluate(mm, s, nullptr)) / (2 * h);
          EXPECT_NEAR(dlogit[static_cast<std::size_t>(j)][static_cast<std::size_t>(t)], fd, 1e-7)
              << "weight " << moment_weight << " trial " << trial << " action " << j << " tap "
              << t;
        }
      }
    }
  }
}

// Tests the gradient of a speed-scaled sample (sigma T + (1 - sigma) identity) against
// central finite differences, and that sigma = 1 is the paper's prediction.
TEST(TransitionLoss, SpeedScaledGradientMatchesFiniteDifferences) {
  const Lattice l(test_spec(6, 6, 5, 6));
  std::mt19937_64 rng(11);
  TransitionModel model = TransitionModel::random(7, 0.7);
  TransitionLoss loss(l, 3.0);
  const State4 from(0.23, 0.31, 0.2, -1.0);
  const Beta beta = random_beta(rng);
  const TransitionSample s =
      TransitionSample::make(l, from, beta, from + State4(0.03, -0.02, 0.01, 0.1), 0.4);
  std::array<Kernel, kNumActions> dk{};
  loss.evaluate(model, s, &dk);
  std::array<Kernel, kNumActions> dlogit{};
  model.kernel_grad_to_logit_grad(dk, dlogit);
  constexpr double h = 1e-6;
  for (int j = 0; j < kNumActions; ++j) {
    for (int t = 0; t < kKernelTaps; t += 5) {
      Kernel lp = model.logits(j), lm = model.logits(j);
      lp[static_cast<std::size_t>(t)] += h;
      lm[static_cast<std::size_t>(t)] -= h;
      TransitionModel mp = model, mm = model;
      mp.set_logits(j, lp);
      mm.set_logits(j, lm);
      const double fd = (loss.evaluate(mp, s, nullptr) - loss.evaluate(mm, s, nullptr)) / (2 * h);
      EXPECT_NEAR(dlogit[static_cast<std::size_t>(j)][static_cast<std::size_t>(t)], fd, 1e-7)
          << "action " << j << " tap " << t;
    }
  }
  const Kernel blended = model.blend(beta);
  const Kernel scaled = speed_scaled_kernel(blended, 0.4);
  EXPECT_LT((expected_offset_cells(scaled) - 0.4 * expected_offset_cells(blended)).norm(), 1e-12);
  EXPECT_EQ(speed_scaled_kernel(blended, 1.0), blended);
  EXPECT_THROW(speed_scaled_kernel(blended, 1.5), std::invalid_argument);
  EXPECT_THROW(TransitionSample::make(l, from, beta, from, -0.1), std::invalid_argument);
}

// Tests the analytic gradient of the cross-entropy (next-state likelihood) term, alone and
// beside the squared and moment terms, at an edge (the fold), in the interior and on a speed-
// scaled sample, against central finite differences on the logits (relative bound: the term's
// derivative grows like 1 / b').
TEST(TransitionLoss, LikelihoodGradientMatchesFiniteDifferences) {
  const Lattice l(test_spec(6, 6, 5, 6));
  std::mt19937_64 rng(13);
  TransitionModel model = TransitionModel::random(5, 0.7);
  struct Weights {
    double moment, likelihood;
  };
  for (const Weights w : {Weights{0.0, 1.0}, Weights{3.0, 0.5}}) {
    TransitionLoss loss(l, w.moment, w.likelihood);
    for (int trial = 0; trial < 3; ++trial) {
      const State4 from =
          trial == 0 ? State4(0.02, 0.26, 0.13, 3.0) : State4(0.23, 0.31, 0.2, -1.0);
      const double speed = trial == 2 ? 0.4 : 1.0;
      const TransitionSample s = TransitionSample::make(
          l, from, random_beta(rng), from + State4(-0.07, 0.05, 0.02, 0.3), speed);
      std::array<Kernel, kNumActions> dk{};
      loss.evaluate(model, s, &dk);
      std::array<Kernel, kNumActions> dlogit{};
      model.kernel_grad_to_logit_grad(dk, dlogit);
      constexpr double h = 1e-6;
      double largest = 0.0;
      for (int j = 0; j < kNumActions; ++j) {
        for (int t = 0; t < kKernelTaps; t += 4) {
          Kernel lp = model.logits(j), lm = model.logits(j);
          lp[static_cast<std::size_t>(t)] += h;
          lm[static_cast<std::size_t>(t)] -= h;
          TransitionModel mp = model, mm = model;
          mp.set_logits(j, lp);
          mm.set_logits(j, lm);
          const double fd =
              (loss.evaluate(mp, s, nullptr) - loss.evaluate(mm, s, nullptr)) / (2 * h);
          const double an = dlogit[static_cast<std::size_t>(j)][static_cast<std::size_t>(t)];
          largest = std::max(largest, std::abs(fd));
          EXPECT_NEAR(an, fd, 1e-6 * std::max(1.0, std::abs(fd)))
              << "weights " << w.moment << "/" << w.likelihood << " trial " << trial << " action "
              << j << " tap " << t;
        }
      }
      EXPECT_GT(largest, 1e-3) << "the check must see a gradient";
    }
  }
}

// Tests that the cross-entropy term is -w sum_s g(s) log(b'(s) + floor): the loss with the
// term minus the loss without it, for two weights, is proportional to the weight and equals
// the hand-computed value on a sample whose prediction is known (identity kernels).
TEST(TransitionLoss, LikelihoodTermValue) {
  const Lattice l(test_spec(6, 6, 5, 6));
  std::array<Kernel, kNumActions> identity{};
  for (Kernel& k : identity) {
    k.fill(0.0);
    k[kCentreTap] = 1.0;
  }
  const TransitionModel model = TransitionModel::from_kernels(identity);
  const State4 from(0.25, 0.25, 0.2, 0.0);
  Beta beta{};
  beta[0] = 1.0;
  // Identity prediction: b' = memberships(from); the next state is one lattice point on.
  const State4 to = from + State4(l.cell(0), 0.0, 0.0, 0.0);
  const TransitionSample s = TransitionSample::make(l, from, beta, to);
  double expected = 0.0;
  for (std::size_t i = 0; i < s.to.size(); ++i) {
    double bp = 0.0;
    for (std::size_t m = 0; m < s.from.size(); ++m) {
      if (s.from.index[m] == s.to.index[i]) bp = s.from.prob[m];
    }
    expected -= s.to.prob[i] * std::log(bp + 1e-4);
  }
  EXPECT_GT(expected, 1.0);  // the prediction misses the next state
  TransitionLoss plain(l, 2.0), one(l, 2.0, 1.0), three(l, 2.0, 3.0);
  const double base = plain.evaluate(model, s, nullptr);
  EXPECT_NEAR(one.evaluate(model, s, nullptr) - base, expected, 1e-9);
  EXPECT_NEAR(three.evaluate(model, s, nullptr) - base, 3.0 * expected, 1e-9);
}

// Tests that the loss refuses a negative or non-finite weight and a floor that is not > 0,
// naming the parameter.
TEST(TransitionLoss, RefusesBadWeights) {
  const Lattice l(test_spec(6, 6, 5, 6));
  const auto message = [&](double m, double w, double f) {
    try {
      TransitionLoss loss(l, m, w, f);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message(-1.0, 0.0, 1e-4).find("moment_weight"), std::string::npos);
  EXPECT_NE(message(0.0, -0.5, 1e-4).find("likelihood_weight"), std::string::npos);
  EXPECT_NE(message(0.0, std::nan(""), 1e-4).find("likelihood_weight"), std::string::npos);
  EXPECT_NE(message(0.0, 1.0, 0.0).find("likelihood_floor"), std::string::npos);
  EXPECT_EQ(message(0.0, 1.0, 1e-4), "");
}

// Tests that training with the likelihood term raises the next-state likelihood of noisy
// motion (the spread the squared and moment terms do not train) on held-out samples of the
// same process, and keeps the mean step within 0.15 cell.
TEST(TrainTransitionModel, LikelihoodTermLearnsTheSpread) {
  const Lattice l(test_spec(12, 12, 8, 8));
  const auto noisy = [&](int n, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0.3, 0.8), uz(0.2, 0.5), uyaw(-kPi, kPi);
    std::normal_distribution<double> noise(0.0, 0.6);  // cells
    std::vector<TransitionSample> out;
    for (int i = 0; i < n; ++i) {
      const State4 s(u(rng), u(rng), uz(rng), uyaw(rng));
      Beta beta{};
      beta[0] = 1.0;  // +x, 0.5 cell per step, noise on x and y
      const State4 next =
          s + State4((0.5 + noise(rng)) * l.cell(0), noise(rng) * l.cell(1), 0.0, 0.0);
      out.push_back(TransitionSample::make(l, s, beta, next));
    }
    return out;
  };
  const auto train = noisy(2000, 21);
  const auto held_out = noisy(500, 22);
  TransitionTrainOptions opt;
  opt.epochs = 10;
  const TransitionModel without = train_transition_model(l, train, opt);
  opt.likelihood_weight = 1.0;
  const TransitionModel with = train_transition_model(l, train, opt);
  // Mean cross-entropy on the held-out samples: (loss with the term) - (loss without).
  TransitionLoss squared(l, 0.0), with_ce(l, 0.0, 1.0);
  const auto cross_entropy = [&](const TransitionModel& m) {
    double sum = 0.0;
    for (const TransitionSample& s : held_out) {
      sum += with_ce.evaluate(m, s, nullptr) - squared.evaluate(m, s, nullptr);
    }
    return sum / static_cast<double>(held_out.size());
  };
  const double ce_without = cross_entropy(without), ce_with = cross_entropy(with);
  std::cout << "held-out cross-entropy: without the term " << ce_without << ", with " << ce_with
            << "\n";
  EXPECT_LT(ce_with, ce_without - 0.05);
  EXPECT_NEAR(with.expected_offset_cells(0)[0], 0.5, 0.15);
}

// Tests that the observed displacement of a sample is in cells, clamped and yaw-wrapped.
TEST(TransitionSample, DisplacementIsInCells) {
  const Lattice l(test_spec(6, 6, 5, 8));
  const TransitionSample s =
      TransitionSample::make(l, State4(0.1, 0.2, 0.1, 3.0), Beta{}, State4(0.15, 0.9, 0.1, -3.0));
  EXPECT_NEAR(s.displacement_cells[0], 0.5, 1e-12);
  EXPECT_NEAR(s.displacement_cells[1], 3.0, 1e-12);  // clamped at y = 0.5
  EXPECT_NEAR(s.displacement_cells[3], (kTwoPi - 6.0) / l.cell(3), 1e-12);
}

// Deterministic sub-cell motion: action j moves its axis by step[j] cells every step.
std::vector<TransitionSample> deterministic_samples(const Lattice& l, const Eigen::Vector4d& step,
                                                    int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.3, 0.8), uz(0.2, 0.5), uyaw(-kPi, kPi);
  std::vector<TransitionSample> samples;
  for (int i = 0; i < n; ++i) {
    const State4 s(u(rng), u(rng), uz(rng), uyaw(rng));
    const int j = static_cast<int>(rng() % kNumActions);
    Beta beta{};
    beta[static_cast<std::size_t>(j)] = 1.0;
    State4 next = s;
    next[action_axis(j)] += action_sign(j) * step[action_axis(j)] * l.cell(action_axis(j));
    samples.push_back(TransitionSample::make(l, s, beta, next));
  }
  return samples;
}

// Tests that with the first-moment term the learned kernels reproduce deterministic sub-cell
// steps within 0.1 cell on every axis.
TEST(TrainTransitionModel, MomentTermLearnsSubCellSteps) {
  const Lattice l(test_spec(12, 12, 8, 8));
  const Eigen::Vector4d step(0.6, 0.45, 0.15, 0.3);
  const auto samples = deterministic_samples(l, step, 3000, 5);
  TransitionTrainOptions opt;
  opt.epochs = 15;
  const TransitionModel learned = train_transition_model(l, samples, opt);
  for (int j = 0; j < kNumActions; ++j) {
    const int a = action_axis(j);
    EXPECT_NEAR(learned.expected_offset_cells(j)[a], action_sign(j) * step[a], 0.1)
        << kActionNames[static_cast<std::size_t>(j)];
  }
}

// Tests that training on data generated from known kernels recovers each action's expected
// displacement within 0.1 cell.
TEST(TrainTransitionModel, RecoversKnownKernels) {
  const Lattice l(test_spec(12, 12, 8, 8));
  const TransitionModel truth = axis_kernels(0.7, 0.1);
  const ActionBasis basis(ActionScale{1, 1, 1, 1});
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> u(0.25, 0.85);
  std::uniform_real_distribution<double> uz(0.2, 0.5);
  std::uniform_real_distribution<double> uyaw(-kPi, kPi);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<TransitionSample> samples;
  for (int n = 0; n < 6000; ++n) {
    const State4 s(u(rng), u(rng), uz(rng), uyaw(rng));
    // Mostly pure actions, some mixes: pick the executed basis action with probability beta_j,
    // then an offset from its true kernel.
    Beta beta{};
    if (n % 3 == 0) {
      beta = random_beta(rng);
    } else {
      beta[rng() % kNumActions] = 1.0;
    }
    double r = unit(rng);
    int j = 0;
    while (j < kNumActions - 1 && r > beta[static_cast<std::size_t>(j)]) {
      r -= beta[static_cast<std::size_t>(j)];
      ++j;
    }
    r = unit(rng);
    int tap = 0;
    while (tap < kKernelTaps - 1 && r > truth.kernel(j)[static_cast<std::size_t>(tap)]) {
      r -= truth.kernel(j)[static_cast<std::size_t>(tap)];
      ++tap;
    }
    const auto o = tap_offset(tap);
    State4 next = s;
    for (int a = 0; a < 4; ++a) next[a] += o[static_cast<std::size_t>(a)] * l.cell(a);
    samples.push_back(TransitionSample::make(l, s, beta, next));
  }
  (void)basis;
  TransitionTrainOptions opt;
  opt.epochs = 12;
  opt.seed = 3;
  std::vector<double> losses;
  const TransitionModel learned = train_transition_model(
      l, samples, opt, [&](const TransitionEpochReport& r) { losses.push_back(r.mean_loss); });
  ASSERT_EQ(losses.size(), 12u);
  EXPECT_LT(losses.back(), losses.front());
  for (int j = 0; j < kNumActions; ++j) {
    const Eigen::Vector4d want = truth.expected_offset_cells(j);
    const Eigen::Vector4d got = learned.expected_offset_cells(j);
    for (int a = 0; a < 4; ++a) {
      EXPECT_NEAR(got[a], want[a], 0.1)
          << kActionNames[static_cast<std::size_t>(j)] << " axis " << a;
    }
  }
}

// Tests that the same seed gives the same model and a different seed a different one.
TEST(TrainTransitionModel, IsDeterministicBySeed) {
  const Lattice l(test_spec(6, 6, 4, 4));
  std::vector<TransitionSample> samples;
  std::mt19937_64 rng(1);
  for (int n = 0; n < 50; ++n) {
    const State4 s(0.2 + 0.001 * n, 0.25, 0.15, 0.1);
    samples.push_back(TransitionSample::make(l, s, random_beta(rng), s + State4(0.05, 0, 0, 0)));
  }
  TransitionTrainOptions opt;
  opt.epochs = 2;
  const auto a = train_transition_model(l, samples, opt);
  const auto b = train_transition_model(l, samples, opt);
  opt.seed = 2;
  const auto c = train_transition_model(l, samples, opt);
  EXPECT_EQ(a.all_logits(), b.all_logits());
  EXPECT_NE(a.all_logits(), c.all_logits());
}

// Tests Table 1 on a demonstration that moves exactly as the model predicts: cosine 1.
TEST(Table1, PerfectModelGivesUnitCosine) {
  const Lattice l(test_spec(20, 20, 10, 8));
  const TransitionModel truth = axis_kernels(0.8, 0.0);
  const ActionBasis basis(ActionScale::from_lattice(l, 0.1));
  Demonstration d;
  d.name = "square";
  d.dt_s = 0.1;
  State4 s(0.5, 0.5, 0.4, 0.0);
  d.state.push_back(s);
  const Velocity4 dirs[4] = {{0.5, 0, 0, 0}, {0, 0.5, 0, 0}, {-0.5, 0, 0, 0}, {0, 0, 0.3, 0}};
  for (int t = 0; t < 40; ++t) {
    const Velocity4 a = dirs[t / 10];
    const Eigen::Vector4d off = truth.expected_offset_cells(basis.beta(a));
    for (int k = 0; k < 4; ++k) s[k] += off[k] * l.cell(k);
    d.action.push_back(a);
    d.state.push_back(s);
  }
  const Demonstration demos[] = {d};
  const Table1 t = evaluate_table1(l, basis, truth, demos);
  EXPECT_EQ(t.samples, 40u);
  EXPECT_NEAR(t.all, 1.0, 1e-9);
  EXPECT_EQ(t.count[0], 10u);
  EXPECT_EQ(t.count[1], 10u);
  EXPECT_EQ(t.count[4], 10u);
  EXPECT_TRUE(std::isnan(t.cosine[5]));
}

}  // namespace
}  // namespace dvpf::core
