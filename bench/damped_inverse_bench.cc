// The planner's 6x6 damped inverse of J_m (eq. 22 with ERRATA E3) on S1's own Jacobians, one per
// control period: Eigen's JacobiSVD inside the singular region against the one-sided Jacobi route that
// replaces it, warm-started from the previous period as in the planner, and cold.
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

// J_m and a right-hand side x every control period of S1 between `from` and `to` [s].
std::vector<Sample> S1Samples(double from, double to) {
  dasr_bench::S1Loop loop;
  std::vector<Sample> samples;
  while (loop.plant().time() < to) {
    const dasr::PlannerCommand& cmd = loop.Plan();
    if (loop.plant().time() >= from) {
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

// Applies `apply(J_m, x, options, &y)` to the samples in order, from the first again after the last (one
// jump back in a thousand calls).
template <typename Apply>
void Run(benchmark::State& bench, double from, double to, Apply apply) {
  const std::vector<Sample> samples = S1Samples(from, to);
  const dasr::DampingOptions& options = S1Damping();
  dasr::SmallVector y;
  std::size_t i = 0, damped = 0, calls = 0;
  for (auto _ : bench) {
    const dasr::DampedInverseInfo info = apply(samples[i].Jm, samples[i].x, options, &y);
    benchmark::DoNotOptimize(y.data());
    damped += info.damped;
    ++calls;
    i = i + 1 == samples.size() ? 0 : i + 1;
  }
  bench.counters["damped_fraction"] = static_cast<double>(damped) / static_cast<double>(calls);
}

// As the planner calls it: one state carried from period to period.
auto Warm() {
  return [state = dasr::DampedInverseState{}](const dasr::SmallMatrix& A, const dasr::SmallVector& x,
                                               const dasr::DampingOptions& options, dasr::SmallVector* y) mutable {
    return dasr::ApplyDampedInverse(A, x, options, y, &state);
  };
}
auto Cold() {
  return [](const dasr::SmallMatrix& A, const dasr::SmallVector& x, const dasr::DampingOptions& options,
            dasr::SmallVector* y) { return dasr::ApplyDampedInverse(A, x, options, y); };
}

// 5.3-6.4 s: inside S1's singular interval (sigma_min(J_m) < xi from 5.297 s to 6.472 s).
void BM_DampedInverseSvdInSingularRegion(benchmark::State& b) { Run(b, 5.3, 6.4, dasr::ApplyDampedInverseBySvd); }
void BM_DampedInverseInSingularRegion(benchmark::State& b) { Run(b, 5.3, 6.4, Warm()); }
void BM_DampedInverseColdInSingularRegion(benchmark::State& b) { Run(b, 5.3, 6.4, Cold()); }
// 0.5-1.5 s: far from it, where the Gauss-Jordan shortcut serves.
void BM_DampedInverseFarFromSingular(benchmark::State& b) { Run(b, 0.5, 1.5, Warm()); }
BENCHMARK(BM_DampedInverseSvdInSingularRegion)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DampedInverseInSingularRegion)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DampedInverseColdInSingularRegion)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DampedInverseFarFromSingular)->Unit(benchmark::kMicrosecond);

}  // namespace
