// The planner's 6x6 damped inverse of J_m (eq. 22 with ERRATA E3) on S1's own Jacobians: the
// JacobiSVD it used inside the singular region against the route through J_m^T J_m that replaces it.
// Run: build/release/dasr_bench --benchmark_filter=DampedInverse --benchmark_repetitions=5
//        --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <vector>

#include "math/damped_inverse.h"
#include "s1_loop.h"

namespace {

struct Sample {
  dasr::SmallMatrix Jm;
  dasr::SmallVector x;
};

// J_m and a right-hand side x every 10 ms of S1 between `from` and `to` [s].
std::vector<Sample> S1Samples(double from, double to) {
  dasr_bench::S1Loop loop;
  std::vector<Sample> samples;
  while (loop.plant().time() < to) {
    const dasr::PlannerCommand& cmd = loop.Plan();
    if (loop.plant().time() >= from && loop.plant().steps() % 10 == 0) {
      // x = J_m times the commanded rates, a right-hand side of the size the planner meets (the cost does
      // not depend on x).
      const dasr::SmallMatrix Jm = loop.plant().kinematics().Jm;
      samples.push_back({Jm, Jm * cmd.theta_dot_a});
    }
    loop.Step(cmd);
  }
  return samples;
}

const dasr::DampingOptions& S1Damping() {
  static const dasr::DampingOptions options = [] {
    const dasr::Scenario s1 = dasr::LoadScenario("S1");
    return dasr::DampingOptions{dasr::DampingSchedule::kPaperCosine, s1.planner.xi, s1.planner.lambda_m};
  }();
  return options;
}

template <dasr::DampedInverseInfo (*Apply)(const dasr::SmallMatrix&, const dasr::SmallVector&,
                                           const dasr::DampingOptions&, dasr::SmallVector*)>
void Run(benchmark::State& bench, double from, double to) {
  const std::vector<Sample> samples = S1Samples(from, to);
  const dasr::DampingOptions& options = S1Damping();
  dasr::SmallVector y;
  std::size_t i = 0, damped = 0, calls = 0;
  for (auto _ : bench) {
    const dasr::DampedInverseInfo info = Apply(samples[i].Jm, samples[i].x, options, &y);
    benchmark::DoNotOptimize(y.data());
    damped += info.damped;
    ++calls;
    i = i + 1 == samples.size() ? 0 : i + 1;
  }
  bench.counters["damped_fraction"] = static_cast<double>(damped) / static_cast<double>(calls);
}

// 5.3-6.4 s: inside S1's singular interval (sigma_min(J_m) < xi from 5.297 s to 6.472 s).
void BM_DampedInverseSvdInSingularRegion(benchmark::State& b) { Run<dasr::ApplyDampedInverseBySvd>(b, 5.3, 6.4); }
void BM_DampedInverseInSingularRegion(benchmark::State& b) { Run<dasr::ApplyDampedInverse>(b, 5.3, 6.4); }
// 0.5-1.5 s: far from it, where the LU shortcut serves.
void BM_DampedInverseFarFromSingular(benchmark::State& b) { Run<dasr::ApplyDampedInverse>(b, 0.5, 1.5); }
BENCHMARK(BM_DampedInverseSvdInSingularRegion)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DampedInverseInSingularRegion)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DampedInverseFarFromSingular)->Unit(benchmark::kMicrosecond);

}  // namespace
