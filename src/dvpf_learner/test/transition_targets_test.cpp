// Issue 10's targets on simulated whole flights the model was not trained on (speed-scaled
// kernels, the frozen conditions of dvpf_sim/README.md). Asserted: under all learnable errors
// at once the learned model at most halves the nominal model's velocity RMSE and predicts the
// next state with a higher likelihood; under each learnable error alone it beats the nominal
// RMSE clearly; under zero-mean noise and without disturbance it matches the nominal RMSE; a
// model trained on swapped actions fails; learning from the whole flight scores the manoeuvre
// as well as learning from the manoeuvre. Over steady steps (command unchanged for 1 s) the
// learned RMSE is at most half the nominal one under all errors and under asymmetric drag.
// With the cross-entropy term (likelihood_weight 0.5) the likelihood beats the nominal one
// under every learnable error. Not met, so not asserted (README, issue 10): half the RMSE
// over all steps under each error alone (the response transient after a command change); half
// over steady steps under a push (a speed-scaled kernel scales every motion with the command,
// so a drift independent of it cannot be represented; the linear map has a bias and does it)
// or a gain error (0.52x); a better likelihood than nominal under zero-mean noise or without
// disturbance (a tie within 0.01 nats).
#include <algorithm>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dvpf/io/demonstration_csv.hpp"
#include "dvpf/learner/transition_job.hpp"
#include "dvpf/sim/dataset.hpp"
#include "dvpf/sim/demonstration.hpp"
#include "dvpf/sim/response_error.hpp"

namespace dvpf::learner {
namespace {

constexpr double kManoeuvre_s = 30.0;

// Whole flights of a condition, as the learner reads them (through the CSV format).
std::vector<core::Demonstration> flights(const std::string& condition,
                                         std::initializer_list<std::uint64_t> seeds,
                                         const io::DvpfConfig& config) {
  sim::DatasetOptions o;
  o.whole_flight.manoeuvre_s = kManoeuvre_s;
  std::vector<core::Demonstration> out;
  for (const std::uint64_t seed : seeds) {
    const sim::Demonstration d =
        sim::fly_condition_flight(o, *sim::disturbance_condition(condition), seed);
    EXPECT_TRUE(d.completed) << condition << " seed " << seed;
    std::ostringstream csv;
    sim::write_demonstration_csv(d, csv);
    const std::string name = condition + "_" + std::to_string(seed);
    out.push_back(io::resample(io::parse_demonstration_csv(csv.str(), name), config.csv_options()));
    out.back().name = name;
  }
  return out;
}

struct Outcome {
  TransitionJobResult result;
  core::TransitionComparison eval;
};

Outcome learn_and_evaluate(const std::vector<core::Demonstration>& train,
                           const std::vector<core::Demonstration>& held_out,
                           const io::DvpfConfig& config) {
  Outcome o{learn_transitions(train, config), {}};
  o.eval = score_transitions(o.result, held_out, config);
  return o;
}

class TransitionTargetsTest : public ::testing::Test {
 protected:
  // Speed-scaled kernels: the paper's kernels predict one motion per direction whatever the
  // commanded speed, so on flights with varied speeds they cannot match the nominal model's
  // RMSE even without disturbance (measured in the issue 10 note).
  static io::DvpfConfig config() {
    io::DvpfConfig c;
    c.training.epochs = 20;
    c.training.speed_scaled = true;
    return c;
  }
  // The cross-entropy term beside the moment term (weight 0.5 with moment weight 5, chosen on
  // dataset seed 1's whole flights, reported on seed 2 and on these flights: README, issue 10).
  static io::DvpfConfig likelihood_config() {
    io::DvpfConfig c = config();
    c.training.likelihood_weight = 0.5;
    return c;
  }
  static Outcome run(const std::string& condition, const io::DvpfConfig& c = config()) {
    return learn_and_evaluate(flights(condition, {1, 2}, c), flights(condition, {101}, c), c);
  }
  static void print(const std::string& condition, const Outcome& o) {
    std::cout << condition << ":\n" << format_comparison(o.eval, "held-out flight");
  }
};

// Tests that under all learnable errors at once the learned model at most halves the nominal
// RMSE and predicts the next state with a higher likelihood than the nominal model.
TEST_F(TransitionTargetsTest, LearnsTheLearnableErrors) {
  const Outcome o = run("learnable");
  print("learnable", o);
  EXPECT_GT(o.eval.learned.samples, 300u);
  EXPECT_LE(o.eval.learned.velocity_rmse_mps, 0.5 * o.eval.nominal.velocity_rmse_mps);
  EXPECT_GT(o.eval.learned.log_likelihood, o.eval.nominal.log_likelihood);
  EXPECT_GT(o.eval.learned.table1_moving.all, o.eval.nominal.table1_moving.all + 0.03);
}

// Tests that under each learnable error alone the nominal model scores clearly below the
// learned one in velocity RMSE.
TEST_F(TransitionTargetsTest, BeatsNominalUnderEachLearnableError) {
  for (const char* condition : {"push", "gain", "drag_asymmetry"}) {
    const Outcome o = run(condition);
    print(condition, o);
    EXPECT_LT(o.eval.learned.velocity_rmse_mps, 0.8 * o.eval.nominal.velocity_rmse_mps)
        << condition;
  }
}

// Tests that under zero-mean noise and without disturbance the learned model matches the
// nominal RMSE (within 10 %): there is nothing to learn but the spread.
TEST_F(TransitionTargetsTest, MatchesNominalWithoutLearnableError) {
  const Outcome noise = run("noise");
  print("noise", noise);
  EXPECT_LE(noise.eval.learned.velocity_rmse_mps, 1.1 * noise.eval.nominal.velocity_rmse_mps);
  const Outcome clean = run("clean");
  print("clean", clean);
  EXPECT_LE(clean.eval.learned.velocity_rmse_mps, 1.1 * clean.eval.nominal.velocity_rmse_mps);
}

// Tests that a model trained with +x and -x swapped fails the held-out evaluation: worse than
// the nominal model in RMSE and likelihood, and far worse than the model trained right.
TEST_F(TransitionTargetsTest, SwappedActionsFailHeldOut) {
  const io::DvpfConfig c = config();
  const std::vector<core::Demonstration> held_out = flights("learnable", {101}, c);
  std::vector<core::Demonstration> train = flights("learnable", {1, 2}, c);
  const Outcome right = learn_and_evaluate(train, held_out, c);
  for (core::Demonstration& d : train) {
    for (core::Velocity4& a : d.action) a[0] = -a[0];
  }
  const Outcome swapped = learn_and_evaluate(train, held_out, c);
  print("learnable, swapped +x/-x", swapped);
  EXPECT_GT(swapped.eval.learned.velocity_rmse_mps, right.eval.nominal.velocity_rmse_mps);
  EXPECT_GT(swapped.eval.learned.velocity_rmse_mps, 2.0 * right.eval.learned.velocity_rmse_mps);
  EXPECT_LT(swapped.eval.learned.log_likelihood, right.eval.learned.log_likelihood);
  EXPECT_LT(swapped.eval.learned.table1_moving.all, right.eval.learned.table1_moving.all - 0.1);
}

// Tests that learning from whole flights (take-off, hover, transits under position hold with
// zero command, landing) scores the manoeuvre as well as learning from the manoeuvre alone.
TEST_F(TransitionTargetsTest, WholeFlightDoesNotSpoilTheManoeuvre) {
  const io::DvpfConfig c = config();
  const std::vector<core::Demonstration> whole = flights("learnable", {1, 2}, c);
  const std::vector<core::Demonstration> held_out = flights("learnable", {101}, c);
  // The manoeuvre alone: from the first to the last moving command.
  const core::StepRule rule = metrics_options(c).steps;
  std::vector<core::Demonstration> moving;
  for (const core::Demonstration& d : whole) {
    std::size_t first = d.steps(), last = 0;
    for (std::size_t t = 0; t < d.steps(); ++t) {
      if (rule.moving(d.action[t])) {
        first = std::min(first, t);
        last = t;
      }
    }
    ASSERT_LT(first, last) << d.name;
    core::Demonstration m = d;
    m.state.assign(d.state.begin() + static_cast<long>(first),
                   d.state.begin() + static_cast<long>(last) + 2);
    m.action.assign(d.action.begin() + static_cast<long>(first),
                    d.action.begin() + static_cast<long>(last) + 1);
    EXPECT_LT(m.steps() + 100, d.steps()) << "the whole flight is not much longer";
    moving.push_back(m);
  }
  const Outcome w = learn_and_evaluate(whole, held_out, c);
  const Outcome m = learn_and_evaluate(moving, held_out, c);
  std::cout << "whole: table1_moving " << w.eval.learned.table1_moving.all << ", rmse "
            << w.eval.learned.velocity_rmse_mps
            << "; manoeuvre only: " << m.eval.learned.table1_moving.all << ", "
            << m.eval.learned.velocity_rmse_mps << "\n";
  EXPECT_GE(w.eval.learned.table1_moving.all, m.eval.learned.table1_moving.all - 0.01);
  EXPECT_LE(w.eval.learned.velocity_rmse_mps, 1.05 * m.eval.learned.velocity_rmse_mps);
  // Every step (take-off, transits) is harder than the manoeuvre: table1 < table1_moving.
  EXPECT_LT(w.eval.learned.table1.all, w.eval.learned.table1_moving.all);
}

// Tests that over steady steps (the command unchanged for 1 s, so the vehicle's response
// transient has settled) the learned model at most halves the nominal RMSE under the errors a
// speed-scaled kernel can represent (a gain per direction: all errors at once, asymmetric
// drag) while over every step it does not: the transient after a command change, which no
// per-action model sees, is the floor there. The steady nominal RMSE is the error itself.
TEST_F(TransitionTargetsTest, SteadyStepsHalveTheNominalError) {
  for (const char* condition : {"learnable", "drag_asymmetry"}) {
    const Outcome o = run(condition);
    print(condition, o);
    EXPECT_GT(o.eval.learned.steady_samples, 100u) << condition;
    EXPECT_LT(o.eval.learned.steady_samples, o.eval.learned.samples / 2) << condition;
    EXPECT_LE(o.eval.learned.velocity_rmse_steady_mps,
              0.5 * o.eval.nominal.velocity_rmse_steady_mps)
        << condition;
  }
  // Without disturbance the nominal model is nearly exact on steady steps: what is left over
  // every step is the transient.
  const Outcome clean = run("clean");
  EXPECT_LT(clean.eval.nominal.velocity_rmse_steady_mps,
            0.3 * clean.eval.nominal.velocity_rmse_mps);
}

// Tests that with the cross-entropy term the learned model predicts the next state with a
// clearly higher likelihood than the nominal model under each learnable error and all of them
// at once, and still beats the nominal RMSE there (measured on these flights: 0.49x all
// errors, 0.80x push, 0.68x gain, 0.71x drag); under zero-mean noise and without disturbance
// it matches the nominal likelihood (within 0.01 nats; it does not beat it: measured -0.005
// and -0.001) and RMSE (within 10 %).
TEST_F(TransitionTargetsTest, LikelihoodTermBeatsTheNominalLikelihood) {
  const io::DvpfConfig c = likelihood_config();
  for (const char* condition : {"learnable", "push", "gain", "drag_asymmetry"}) {
    const Outcome o = run(condition, c);
    print(std::string(condition) + " (likelihood term)", o);
    EXPECT_GT(o.eval.learned.log_likelihood, o.eval.nominal.log_likelihood + 0.02) << condition;
    const double bound = std::string(condition) == "learnable" ? 0.55 : 0.85;
    EXPECT_LE(o.eval.learned.velocity_rmse_mps, bound * o.eval.nominal.velocity_rmse_mps)
        << condition;
  }
  for (const char* condition : {"noise", "clean"}) {
    const Outcome o = run(condition, c);
    print(std::string(condition) + " (likelihood term)", o);
    EXPECT_GT(o.eval.learned.log_likelihood, o.eval.nominal.log_likelihood - 0.01) << condition;
    EXPECT_LE(o.eval.learned.velocity_rmse_mps, 1.1 * o.eval.nominal.velocity_rmse_mps)
        << condition;
  }
}

}  // namespace
}  // namespace dvpf::learner
