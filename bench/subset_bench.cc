// The bookkeeping subset simulation adds per evaluated point (issue 17): the algorithm alone, on a
// linear limit state that costs nothing to evaluate (p = 1e-6, N = 1500, d = 17 and 50), so that the
// time per point is the chains' candidates, the sorting and the correlation factors. Against a trial
// of 20 to 100 ms it must be negligible.
#include <benchmark/benchmark.h>

#include <cmath>

#include "rare/subset_simulation.h"

namespace {

void BM_SubsetBookkeepingPerPoint(benchmark::State& bench) {
  const int d = static_cast<int>(bench.range(0));
  dasr::SubsetOptions options;
  options.samples_per_level = 1500;
  const double scale = 1.0 / std::sqrt(static_cast<double>(d));
  const dasr::SubsetEvaluator linear = [&](const std::vector<dasr::SubsetPoint>& batch) {
    std::vector<double> g;
    g.reserve(batch.size());
    for (const dasr::SubsetPoint& p : batch) g.push_back(4.7534 - p.u.sum() * scale);
    return g;
  };
  std::int64_t points = 0;
  std::uint64_t seed = 1;
  for (auto _ : bench) {
    options.seed = seed++;
    points += dasr::RunSubsetSimulation(d, options, linear).evaluations;
  }
  bench.SetItemsProcessed(points);
}
BENCHMARK(BM_SubsetBookkeepingPerPoint)->Arg(17)->Arg(50)->Unit(benchmark::kMillisecond);

}  // namespace
