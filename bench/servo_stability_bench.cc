// The largest servo gain kv (joints and wheels alike) at which S1 on the dynamic plant runs its 20 s
// without a numerical failure, per MuJoCo integrator and MuJoCo step (the 1-ms control period split
// into 1, 4 or 16 steps): a bisection in log10 kv over [1, 10^7] to a factor of 1.1, reported as the
// counter kv_stable (the benchmark's time is the bisection's; about a minute for all nine). Run:
//   build/release/dasr_bench --benchmark_filter=LargestStableServoGain
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>

#include "scenario/run_scenario.h"
#include "scenario/scenario_file.h"

namespace {

bool Stable(double kv, dasr::Integrator integrator, int substeps) {
  dasr::Scenario s1 = dasr::LoadScenario("S1");
  s1.plant.model = dasr::PlantModel::kDynamic;
  s1.plant.servo.gain = s1.plant.servo.wheel_gain = kv;
  s1.plant.servo.integrator = integrator;
  s1.plant.servo.substeps = substeps;
  return dasr::RunScenario(s1).outcome == dasr::RunOutcome::kCompleted;
}

void BM_LargestStableServoGain(benchmark::State& bench) {
  const auto integrator = static_cast<dasr::Integrator>(bench.range(0));
  const int substeps = static_cast<int>(bench.range(1));
  double stable = 0.0;
  for (auto _ : bench) {
    double lo = 0.0, hi = 7.0;  // log10 kv
    if (Stable(std::pow(10.0, hi), integrator, substeps)) {
      lo = hi;
    } else {
      while (hi - lo > std::log10(1.1)) {
        const double mid = 0.5 * (lo + hi);
        (Stable(std::pow(10.0, mid), integrator, substeps) ? lo : hi) = mid;
      }
    }
    stable = std::pow(10.0, lo);
  }
  bench.counters["kv_stable"] = stable;
  char label[64];
  std::snprintf(label, sizeof(label), "%s, MuJoCo step %g us", dasr::ToString(integrator), 1000.0 / substeps);
  bench.SetLabel(label);
}
BENCHMARK(BM_LargestStableServoGain)
    ->ArgsProduct({{static_cast<int>(dasr::Integrator::kEuler), static_cast<int>(dasr::Integrator::kRk4),
                    static_cast<int>(dasr::Integrator::kImplicit)},
                   {1, 4, 16}})
    ->Iterations(1)
    ->Repetitions(1)  // a characterisation, not a timing: once, whatever --benchmark_repetitions says
    ->Unit(benchmark::kSecond);

}  // namespace
