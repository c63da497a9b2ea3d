// Benchmarks: simulator real-time factor (one core, no camera) and camera render rate.
// Counters: "rtf" = simulated seconds per wall second; "fps" = rendered frames per second.
#include <benchmark/benchmark.h>

#include "dvpf/sim/circle_expert.hpp"
#include "dvpf/sim/rgbd_camera.hpp"
#include "dvpf/sim/simulator.hpp"
#include "dvpf/sim/world_generator.hpp"

namespace dvpf::sim {
namespace {

// One simulated second of velocity-mode flight at 1 kHz physics with two fans, control noise
// and mocap, in a random obstacle world (collision checks on).
void BM_SimulatorOneSecond(benchmark::State& state) {
  SimulatorConfig c;
  c.world = generate_world(WorldGeneratorParams{}, 3);
  Fan f;
  f.p_W_m = Eigen::Vector3d(-3.0, 0.0, 1.0);
  c.world.fans = {f, f};
  c.world.fans[1].p_W_m.y() = 1.0;
  c.control_noise.std_mps = 0.1;
  c.start_hovering = true;
  c.initial_p_W_m = *c.world.start_m;
  Simulator sim(c);
  sim.set_mode(FlightMode::kVelocity);
  double sign = 1.0;
  for (auto _ : state) {
    for (int k = 0; k < 100; ++k) {
      sim.set_velocity_command(VelocityCommand{Eigen::Vector3d(0.2 * sign, 0.0, 0.0), 0.1});
      sim.step(10'000'000);
      benchmark::DoNotOptimize(sim.take_mocap_samples());
    }
    sign = -sign;
  }
  state.counters["rtf"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SimulatorOneSecond)->Unit(benchmark::kMillisecond);

// A whole circle flight (2 laps of the real-flight circle, ~38 s simulated) per iteration.
void BM_CircleFlight(benchmark::State& state) {
  CircleExpertParams cp;
  double simulated_s = 0.0;
  for (auto _ : state) {
    SimulatorConfig c;
    c.initial_p_W_m = Eigen::Vector3d(cp.center_W_m.x(), cp.center_W_m.y(), 0.0);
    Simulator sim(c);
    const Demonstration d = fly_circle(sim, cp);
    simulated_s += d.samples.back().t_s;
    benchmark::DoNotOptimize(d.mean_tracking_error_m);
  }
  state.counters["rtf"] = benchmark::Counter(simulated_s, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_CircleFlight)->Unit(benchmark::kMillisecond);

void BM_CameraRender(benchmark::State& state) {
  RgbdCameraParams p;
  p.width_px = static_cast<int>(state.range(0));
  p.height_px = static_cast<int>(state.range(1));
  const RgbdCamera cam(p);
  const World w = generate_world(WorldGeneratorParams{}, 3);
  pcl::PointCloud<pcl::PointXYZRGB> cloud;
  std::uint64_t frame = 0;
  for (auto _ : state) {
    cam.render(w, Eigen::Vector3d(0.0, 0.0, 1.0), 0.15, frame++, cloud);
    benchmark::DoNotOptimize(cloud.points.data());
  }
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_CameraRender)->Args({160, 120})->Args({320, 240})->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace dvpf::sim
