// One control step (measure + plan + plant step) on S1, and a whole 20-s S1 run at 1 kHz.
// Run: build/release/dasr_bench --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include "s1_loop.h"
#include "scenario/run_scenario.h"

namespace {

// Times S1's control step; `start` picks where on the path (5.9 s: inside the singular region,
// where the damped inverse works; 1 s: far from it, where the LU shortcut serves).
void ControlStep(benchmark::State& bench, double start) {
  dasr_bench::S1Loop loop;
  auto step = [&loop]() { loop.Step(loop.Plan()); };
  while (loop.plant().time() < start) step();
  const std::int64_t start_steps = loop.plant().steps();
  for (auto _ : bench) {
    step();
    if (loop.plant().steps() > start_steps + 200) {  // stay in the same stretch of the path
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

void BM_S1WholeRun(benchmark::State& bench) {
  const dasr::Scenario s1 = dasr::LoadScenario("S1");
  for (auto _ : bench) benchmark::DoNotOptimize(dasr::RunScenario(s1).metrics.max_position_error_m);
}
BENCHMARK(BM_S1WholeRun)->Unit(benchmark::kMillisecond);

}  // namespace
