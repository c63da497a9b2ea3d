// dvpf_bench: dvpf_core's kernels and their LibTorch peers side by side, in one process, on
// the same lattice (32 x 32 x 16 x 16), the same inputs and the same thread count. Every peer
// is checked against the dvpf_core result before it is timed; a case whose peer disagrees is
// reported as FAILED and the exit status is 1. Timings alternate ours / peer in blocks (see
// time_pair) so that a background load falls on both. See src/dvpf_bench/README.md.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <iostream>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <torch/torch.h>

#include "dvpf/bench/torch_peers.hpp"
#include "dvpf/core/belief_filter.hpp"
#include "dvpf/core/reward_learner.hpp"
#include "dvpf/core/value_iteration.hpp"
#include "dvpf/io/args.hpp"
#include "dvpf/io/stop_signal.hpp"

namespace {

using namespace dvpf;
using Clock = std::chrono::steady_clock;

struct Settings {
  int threads = 2;
  int repetitions = 15;
  double min_time_s = 0.5;
  int irl_repetitions = 3;
  std::vector<std::string> only;
};

struct Stats {
  double median_ms = 0.0, p90_ms = 0.0;
  int n = 0;
};

Stats stats(std::vector<double> ms) {
  Stats s;
  s.n = static_cast<int>(ms.size());
  if (ms.empty()) return s;
  std::sort(ms.begin(), ms.end());
  const std::size_t n = ms.size();
  s.median_ms = n % 2 ? ms[n / 2] : 0.5 * (ms[n / 2 - 1] + ms[n / 2]);
  // Nearest rank.
  s.p90_ms = ms[static_cast<std::size_t>(std::ceil(0.9 * static_cast<double>(n))) - 1];
  return s;
}

void check_stop() {
  if (io::stop_requested()) throw io::StopRequested{io::stop_signal()};
}

double time_ms(const std::function<void()>& f) {
  const auto t0 = Clock::now();
  f();
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// Times ours and the peer in alternating blocks: 2 warm-up runs each, then 5 rounds of (ours
// block, pause, peer block, pause), each block at least ceil(reps / 5) runs and min_time_s / 5
// seconds. Blocks rather than single runs: LibTorch's OpenMP workers spin for a while after
// each parallel region and would take the cores from the dvpf_core run that follows; the
// 50 ms pause lets them sleep. Rounds rather than one block each: a background load that
// comes and goes falls on both sides.
std::pair<Stats, Stats> time_pair(const Settings& s, const std::function<void()>& ours,
                                  const std::function<void()>& peer, int reps) {
  constexpr int kRounds = 5;
  const auto pause = [] { std::this_thread::sleep_for(std::chrono::milliseconds(50)); };
  for (int i = 0; i < 2; ++i) {
    ours();
    peer();
    check_stop();
  }
  pause();
  const int per_block = (reps + kRounds - 1) / kRounds;
  const double block_ms = 1e3 * s.min_time_s / kRounds;
  std::vector<double> a, b;
  const auto block = [&](const std::function<void()>& f, std::vector<double>& out) {
    double spent = 0.0;
    for (int n = 0; n < per_block || (spent < block_ms && n < 400); ++n) {
      out.push_back(time_ms(f));
      spent += out.back();
      check_stop();
    }
    pause();
  };
  for (int round = 0; round < kRounds; ++round) {
    block(ours, a);
    block(peer, b);
  }
  return {stats(a), stats(b)};
}

core::LatticeSpec bench_spec() {
  core::LatticeSpec spec;
  spec.x = {-2.5, 2.5, 32};
  spec.y = {-2.5, 2.5, 32};
  spec.z = {0.0, 2.0, 16};
  spec.yaw_bins = 16;
  return spec;
}

// The inputs of src/dvpf_core/bench (the same seeds), so the figures compare with
// dvpf_core_bench's.
core::State4 circle_state(int step) {
  const double th = 0.04 * step;
  return {1.5 * std::cos(th), 1.5 * std::sin(th), 0.8, core::wrap_angle(th + core::kPi / 2)};
}

core::Kernel bench_kernel(const core::Lattice& l, int step) {
  const core::TransitionModel m = core::TransitionModel::random(5, 1.0);
  const core::ActionBasis basis(core::ActionScale::from_lattice(l, 0.0625));
  const core::Velocity4 v =
      core::Lattice::difference(circle_state(step), circle_state(step + 1)) / 0.0625;
  return m.blend(basis.beta(v));
}

core::TransitionModel sparse_axis_model() {
  std::array<core::Kernel, core::kNumActions> kernels{};
  for (int a = 0; a < core::kNumActions; ++a) {
    std::array<int, 4> off{0, 0, 0, 0};
    off[static_cast<std::size_t>(core::action_axis(a))] = core::action_sign(a);
    kernels[static_cast<std::size_t>(a)][core::kCentreTap] = 0.5;
    kernels[static_cast<std::size_t>(a)]
           [static_cast<std::size_t>(core::tap_index(off[0], off[1], off[2], off[3]))] += 0.5;
  }
  return core::TransitionModel::from_kernels(kernels);
}

core::Demonstration long_circle_demo() {
  core::Demonstration d;
  d.dt_s = 1.0 / 16.0;
  const double omega = 1.4 / 1.75;
  for (int t = 0; t <= 15000; ++t) {
    const double phase = omega * d.dt_s * t;
    d.state.emplace_back(1.75 * std::cos(phase), 1.75 * std::sin(phase),
                         0.75 + 0.2 * std::sin(0.05 * phase),
                         core::wrap_angle(phase + core::kPi / 2.0));
  }
  for (std::size_t t = 0; t + 1 < d.state.size(); ++t) d.action.push_back(d.executed_velocity(t));
  return d;
}

struct Row {
  std::string name;
  Stats ours, peer;
  std::string check;  // what was checked and the measured difference
  bool ok = true;
  bool lower_bound = false;  // the peer figure is a lower bound of a full peer
};

void print_row(const Row& r) {
  char line[512];
  const double ratio = r.peer.median_ms / r.ours.median_ms;
  std::snprintf(line, sizeof line, "%-28s %10.3f %10.3f %6d | %10.3f %10.3f %6d | %s%8.1fx  %s%s",
                r.name.c_str(), r.ours.median_ms, r.ours.p90_ms, r.ours.n, r.peer.median_ms,
                r.peer.p90_ms, r.peer.n, r.lower_bound ? ">=" : "  ", ratio,
                r.ok ? "" : "FAILED: ", r.check.c_str());
  std::cout << line << std::endl;
}

std::string fmt(const char* f, double a, double b) {
  char buf[160];
  std::snprintf(buf, sizeof buf, f, a, b);
  return buf;
}

bool selected(const Settings& s, const std::string& name) {
  return s.only.empty() || std::find(s.only.begin(), s.only.end(), name) != s.only.end();
}

// VI sweep: ours (ValueIteration) against bench::VISweep on the same R and V; checks Q after
// one sweep from a random V.
Row vi_case(const Settings& s, const std::string& name, const core::TransitionModel& model,
            double* peer_sweep_ms) {
  const core::Lattice l(bench_spec());
  core::ValueIterationOptions o;
  o.threads = s.threads;
  core::ValueIteration vi(l, model, o);
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (auto& r : vi.reward()) r = u(rng);
  std::vector<float> v0(l.size());
  for (auto& v : v0) v = u(rng);
  std::array<core::Kernel, core::kNumActions> kernels{};
  for (int a = 0; a < core::kNumActions; ++a) {
    kernels[static_cast<std::size_t>(a)] = vi.effective_kernel(a);
  }
  bench::VISweep peer(l, kernels, o.gamma);
  std::vector<float> rcopy(vi.reward().begin(), vi.reward().end());
  const torch::Tensor r = torch::from_blob(
      rcopy.data(), {core::kNumActions, l.nyaw(), l.nz(), l.ny(), l.nx()}, torch::kFloat32);
  torch::Tensor v =
      torch::from_blob(v0.data(), {l.nyaw(), l.nz(), l.ny(), l.nx()}, torch::kFloat32).clone();
  Row row;
  row.name = name;
  // Check: one sweep from the same V, Q compared.
  vi.set_value(v0);
  const double res_ours = vi.sweep();
  torch::Tensor q;
  const double res_peer = peer.sweep(r, v, &q);
  const auto qours = vi.q();
  const torch::Tensor qo =
      torch::from_blob(const_cast<float*>(qours.data()), q.sizes(), torch::kFloat32);
  const double max_diff = (qo - q).abs().max().item<double>();
  const double scale = qo.abs().max().item<double>();
  row.ok = max_diff <= 1e-5 * std::max(1.0, scale) && std::abs(res_ours - res_peer) <= 1e-5;
  row.check = fmt("Q max|diff| %.1e (|Q| <= %.2f, float32)", max_diff, scale);
  const auto [a, b] = time_pair(
      s, [&] { vi.sweep(); }, [&] { peer.sweep(r, v); }, s.repetitions);
  row.ours = a;
  row.peer = b;
  if (peer_sweep_ms != nullptr) *peer_sweep_ms = b.median_ms;
  return row;
}

Row predict_case(const Settings& s, bool float32) {
  const core::Lattice l(bench_spec());
  std::vector<double> b(l.size(), 1.0 / static_cast<double>(l.size())), pred(l.size(), 0.0);
  // A non-uniform input for the check (every cell nonzero, the edges included).
  std::vector<double> check_in(l.size());
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double total = 0.0;
  for (double& x : check_in) total += (x = u(rng));
  for (double& x : check_in) x /= total;
  const core::Kernel k = bench_kernel(l, 0);
  core::DensePredictor predictor(l, s.threads);
  Row row;
  row.name = float32 ? "predict_dense (peer float32)" : "predict_dense";
  predictor.predict(k, check_in, pred);
  torch::Tensor tin = bench::lattice_view(l, std::span<double>(check_in));
  if (float32) tin = tin.to(torch::kFloat32);
  const torch::Tensor tout = bench::predict_dense(k, tin).to(torch::kFloat64);
  const torch::Tensor ours = bench::lattice_view(l, std::span<double>(pred));
  const double max_diff = (ours - tout).abs().max().item<double>();
  const double scale = ours.abs().max().item<double>();
  const double tol = float32 ? 1e-5 : 1e-9;
  row.ok = max_diff <= tol * scale;
  row.check = fmt(float32 ? "max|diff| %.1e of max %.1e (float32)" : "max|diff| %.1e of max %.1e",
                  max_diff, scale);
  torch::Tensor tb = bench::lattice_view(l, std::span<double>(b));
  if (float32) tb = tb.to(torch::kFloat32);
  const auto [a, c] = time_pair(
      s, [&] { predictor.predict(k, b, pred); }, [&] { (void)bench::predict_dense(k, tb); },
      s.repetitions);
  row.ours = a;
  row.peer = c;
  return row;
}

// One dense belief step (predict + correct) along the bench circle, as BM_BeliefStepDense.
Row dense_step_case(const Settings& s) {
  const core::Lattice l(bench_spec());
  const core::ObservationModel obs = core::ObservationModel::from_lattice(l, 0.35);
  std::vector<double> b(l.size(), 0.0), pred(l.size(), 0.0);
  core::SparseBelief::from_memberships(l.memberships(circle_state(0))).to_dense(b);
  std::vector<double> peer_b = b;
  torch::Tensor tb = bench::lattice_view(l, std::span<double>(peer_b)).clone();
  const core::Kernel k = bench_kernel(l, 0);
  core::DensePredictor predictor(l, s.threads);
  Row row;
  row.name = "belief step dense";
  // Check: 5 steps of each from the same belief.
  double max_diff = 0.0;
  for (int step = 1; step <= 5; ++step) {
    predictor.predict(k, b, pred);
    core::correct_dense(l, obs, circle_state(step), pred);
    b.swap(pred);
    tb = bench::predict_dense(k, tb);
    if (!bench::correct_dense(l, obs, circle_state(step), tb)) row.ok = false;
    max_diff = (bench::lattice_view(l, std::span<double>(b)) - tb).abs().max().item<double>();
  }
  row.ok = row.ok && max_diff <= 1e-9;
  row.check = fmt("belief max|diff| %.1e after 5 steps%.0s", max_diff, 0.0);
  int step = 5, peer_step = 5;
  const auto [a, c] = time_pair(
      s,
      [&] {
        predictor.predict(k, b, pred);
        core::correct_dense(l, obs, circle_state(++step), pred);
        b.swap(pred);
      },
      [&] {
        tb = bench::predict_dense(k, tb);
        bench::correct_dense(l, obs, circle_state(++peer_step), tb);
      },
      s.repetitions);
  row.ours = a;
  row.peer = c;
  return row;
}

// One sparse belief step (BeliefFilter predict + correct), as BM_BeliefStepSparse.
Row sparse_step_case(const Settings& s) {
  const core::Lattice l(bench_spec());
  core::BeliefFilter::Options opt;
  opt.observation = core::ObservationModel::from_lattice(l, 0.35);
  opt.prune_threshold = 1e-10;
  core::BeliefFilter filter(l, opt);
  bench::SparseFilter peer(l, opt);
  filter.reset(circle_state(0));
  peer.reset(filter.belief());
  std::vector<core::Kernel> kernels;
  for (int i = 0; i < 64; ++i) kernels.push_back(bench_kernel(l, i));
  Row row;
  row.name = "belief step sparse";
  double max_diff = 0.0;
  bool same_support = true;
  for (int step = 0; step < 20; ++step) {
    filter.predict(kernels[static_cast<std::size_t>(step)]);
    filter.correct(circle_state(step + 1));
    peer.predict(kernels[static_cast<std::size_t>(step)]);
    if (!peer.correct(circle_state(step + 1))) row.ok = false;
  }
  const core::SparseBelief pb = peer.belief();
  const core::SparseBelief& ob = filter.belief();
  same_support = pb.index == ob.index;
  if (same_support) {
    for (std::size_t i = 0; i < ob.size(); ++i) {
      max_diff = std::max(max_diff, std::abs(pb.prob[i] - ob.prob[i]));
    }
  }
  row.ok = row.ok && same_support && max_diff <= 1e-9;
  row.check = same_support ? fmt("same support (%.0f cells), max|diff| %.1e after 20 steps",
                                 static_cast<double>(ob.size()), max_diff)
                           : "supports differ after 20 steps";
  int step = 20, peer_step = 20;
  const auto [a, c] = time_pair(
      s,
      [&] {
        filter.predict(kernels[static_cast<std::size_t>(step % 64)]);
        filter.correct(circle_state(++step));
      },
      [&] {
        peer.predict(kernels[static_cast<std::size_t>(peer_step % 64)]);
        peer.correct(circle_state(++peer_step));
      },
      s.repetitions);
  row.ours = a;
  row.peer = c;
  return row;
}

// One IRL epoch (RewardLearner::train_epoch, 15,000 steps, 118 sweeps). The peer figure is a
// lower bound: the epoch's sweeps alone at the LibTorch sweep's median (no QMDP steps, no
// optimiser), so the ratio is at least the one printed.
Row irl_case(const Settings& s, bool dense, double peer_sweep_ms) {
  const core::Lattice lattice(bench_spec());
  const core::ActionBasis basis(core::ActionScale::from_lattice(lattice, 1.0 / 16.0));
  const core::TransitionModel model =
      dense ? core::TransitionModel::random(1, 0.5) : sparse_axis_model();
  core::RewardTrainOptions options;
  options.chunk_steps = 128;
  options.vi.threads = s.threads;
  core::RewardLearner learner(lattice, model, basis, options);
  const std::vector<core::Demonstration> demos{long_circle_demo()};
  learner.add_demonstrations(demos);
  learner.train_epoch();  // warm-up
  std::vector<double> ms;
  for (int i = 0; i < s.irl_repetitions; ++i) {
    ms.push_back(time_ms([&] { learner.train_epoch(); }));
    check_stop();
  }
  Row row;
  row.name = dense ? "IRL epoch (dense kernels)" : "IRL epoch (sparse kernels)";
  row.ours = stats(ms);
  const double sweeps = static_cast<double>(learner.num_chunks());
  row.peer.median_ms = sweeps * peer_sweep_ms;
  row.peer.p90_ms = row.peer.median_ms;
  row.peer.n = 0;
  row.lower_bound = true;
  row.check =
      fmt("peer = %.0f sweeps x its VI sweep median (%.2f ms): lower bound", sweeps, peer_sweep_ms);
  return row;
}

int run(const Settings& s) {
  torch::set_num_threads(s.threads);
  at::set_num_interop_threads(1);
  std::cout << "dvpf_bench: lattice 32x32x16x16 (262,144 cells), " << s.threads
            << " thread(s) for dvpf_core and LibTorch " << TORCH_VERSION
            << " (torch::get_num_threads() = " << torch::get_num_threads() << "), "
            << std::thread::hardware_concurrency() << " hardware threads\n";
  char head[256];
  std::snprintf(head, sizeof head, "%-28s %10s %10s %6s | %10s %10s %6s | %10s  %s\n", "case",
                "ours ms", "p90", "n", "torch ms", "p90", "n", "torch/ours", "check");
  std::cout << head << std::string(120, '-') << std::endl;
  bool ok = true;
  const auto emit = [&](const Row& r) {
    print_row(r);
    ok = ok && r.ok;
  };
  double peer_dense_sweep = 0.0, peer_sparse_sweep = 0.0;
  const bool irl_dense = selected(s, "irl_dense"), irl_sparse = selected(s, "irl_sparse");
  if (selected(s, "vi_dense") || irl_dense) {
    emit(vi_case(s, "VI sweep (dense kernels)", core::TransitionModel::random(1, 0.5),
                 &peer_dense_sweep));
  }
  if (selected(s, "vi_sparse") || irl_sparse) {
    emit(vi_case(s, "VI sweep (sparse kernels)", sparse_axis_model(), &peer_sparse_sweep));
  }
  if (selected(s, "predict_dense")) emit(predict_case(s, false));
  if (selected(s, "predict_dense_f32")) emit(predict_case(s, true));
  if (selected(s, "step_dense")) emit(dense_step_case(s));
  if (selected(s, "step_sparse")) emit(sparse_step_case(s));
  if (irl_sparse) emit(irl_case(s, false, peer_sparse_sweep));
  if (irl_dense) emit(irl_case(s, true, peer_dense_sweep));
  if (!ok) std::cerr << "dvpf_bench: a peer disagrees with dvpf_core (FAILED above)\n";
  return ok ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    Settings s;
    std::string only;
    io::ArgParser p("dvpf_bench",
                    "dvpf_core's kernels beside their LibTorch peers in one process: VI sweep "
                    "(dense and sparse kernels), dense prediction, dense and sparse belief steps, "
                    "IRL epoch. Prints median and p90 per side (ms) and the ratio torch/ours; "
                    "every peer is checked against dvpf_core first (exit 1 when one disagrees).");
    p.option("--threads", "N", "threads for dvpf_core and torch::set_num_threads (default 2)",
             &s.threads);
    p.option("--repetitions", "N", "at least N timed runs per side and case (default 15)",
             &s.repetitions);
    p.option("--min-time", "S", "and at least S seconds per side and case (default 0.5)",
             &s.min_time_s);
    p.option("--irl-repetitions", "N", "timed IRL epochs (default 3)", &s.irl_repetitions);
    p.option("--only", "LIST",
             "comma-separated cases: vi_dense, vi_sparse, predict_dense, predict_dense_f32, "
             "step_dense, step_sparse, irl_sparse, irl_dense (default: all)",
             &only);
    const std::vector<std::string> args(argv + 1, argv + argc);
    if (!p.parse(args)) {
      std::cout << p.help();
      return 0;
    }
    const std::vector<std::string> known{"vi_dense",          "vi_sparse",  "predict_dense",
                                         "predict_dense_f32", "step_dense", "step_sparse",
                                         "irl_sparse",        "irl_dense"};
    std::stringstream list(only);
    for (std::string item; std::getline(list, item, ',');) {
      if (item.empty()) continue;
      if (std::find(known.begin(), known.end(), item) == known.end()) {
        throw io::UsageError("--only: unknown case '" + item + "'");
      }
      s.only.push_back(item);
    }
    if (s.threads < 1 || s.threads > 256) {
      throw io::UsageError("--threads " + std::to_string(s.threads) + ": must be in [1, 256]");
    }
    if (s.repetitions < 1) throw io::UsageError("--repetitions must be >= 1");
    if (s.irl_repetitions < 1) throw io::UsageError("--irl-repetitions must be >= 1");
    if (!(s.min_time_s >= 0.0) || !std::isfinite(s.min_time_s)) {
      throw io::UsageError("--min-time must be finite and >= 0");
    }
    io::install_stop_handlers();
    return run(s);
  } catch (const io::UsageError& e) {
    std::cerr << "dvpf_bench: " << e.what() << " (see --help)\n";
    return 2;
  } catch (const io::StopRequested& e) {
    std::cerr << "dvpf_bench: stopped by signal " << e.signal << "\n";
    return 128 + e.signal;
  } catch (const std::exception& e) {
    std::cerr << "dvpf_bench: error: " << e.what() << "\n";
    return 1;
  }
}
