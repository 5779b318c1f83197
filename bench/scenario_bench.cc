// One control step (measure + plan + plant step) on S1, and a whole 20-s S1 run at 1 kHz.
// Run: build/release/dasr_bench --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include "s1_loop.h"
#include "scenario/run_scenario.h"

namespace {

// Times S1's control step; `start` picks where on the path (5.9 s: inside the singular region,
// where the damped inverse works; 1 s: far from it, where the LU shortcut serves), on `model`.
void ControlStep(benchmark::State& bench, double start, dasr::PlantModel model = dasr::PlantModel::kKinematic) {
  dasr_bench::S1Loop loop(model);
  auto step = [&loop]() { loop.Step(loop.Plan()); };
  while (loop.plant().time() < start) step();
  const double stretch_end = loop.plant().time() + 0.2;  // [s]
  for (auto _ : bench) {
    step();
    if (loop.plant().time() > stretch_end) {  // stay in the same stretch of the path
      bench.PauseTiming();
      loop.Restart();
      while (loop.plant().time() < start) step();
      bench.ResumeTiming();
    }
  }
}

void BM_S1ControlStepFarFromSingular(benchmark::State& bench) { ControlStep(bench, 1.0); }
void BM_S1ControlStepInSingularRegion(benchmark::State& bench) { ControlStep(bench, 5.9); }
BENCHMARK(BM_S1ControlStepFarFromSingular)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_S1ControlStepInSingularRegion)->Unit(benchmark::kMicrosecond);

// The same steps on the dynamic plant (MuJoCo's implicit integrator, one step per period, the
// default servos): bench_main.cc prints their cost against the kinematic plant's.
void BM_S1DynamicControlStepFarFromSingular(benchmark::State& bench) { ControlStep(bench, 1.0, dasr::PlantModel::kDynamic); }
void BM_S1DynamicControlStepInSingularRegion(benchmark::State& bench) { ControlStep(bench, 5.9, dasr::PlantModel::kDynamic); }
BENCHMARK(BM_S1DynamicControlStepFarFromSingular)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_S1DynamicControlStepInSingularRegion)->Unit(benchmark::kMicrosecond);

void BM_S1WholeRun(benchmark::State& bench) {
  const dasr::Scenario s1 = dasr::LoadScenario("S1");
  for (auto _ : bench) benchmark::DoNotOptimize(dasr::RunScenario(s1).metrics.max_position_error_m);
}
BENCHMARK(BM_S1WholeRun)->Unit(benchmark::kMillisecond);

void BM_S1DynamicWholeRun(benchmark::State& bench) {
  dasr::Scenario s1 = dasr::LoadScenario("S1");
  s1.plant.model = dasr::PlantModel::kDynamic;
  for (auto _ : bench) benchmark::DoNotOptimize(dasr::RunScenario(s1).metrics.max_position_error_m);
}
BENCHMARK(BM_S1DynamicWholeRun)->Unit(benchmark::kMillisecond);

}  // namespace
