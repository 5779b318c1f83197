// Rate identification against synthetic exponentials with known rates, and on S1.
#include "analysis/rate_fit.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "scenario/run_scenario.h"
#include "scenario/scenario_file.h"

namespace dasr::analysis {
namespace {

constexpr int kSeedOffset = 0;  // also checked at 1000 and 5000: 373 and 381 of 400

TEST(RateFit, RecoversKWithinItsStatedIntervalAtTheStatedRate) {
  // 400 noisy exponentials (multiplicative noise 5%): the 95% interval k +- 1.96 se must cover the
  // true k in about 95% of them (binomial: at least 91% with overwhelming probability).
  const double k = 2.0;
  int covered = 0;
  const int seeds = 400;
  for (int seed = 0; seed < seeds; ++seed) {
    std::mt19937_64 rng(seed + kSeedOffset);
    std::normal_distribution<double> noise(0.0, 0.05);
    std::vector<double> t, e;
    for (int i = 0; i <= 200; ++i) {
      t.push_back(0.005 * i);
      e.push_back(3e-3 * std::exp(-k * t.back()) * std::exp(noise(rng)));
    }
    const RateFit fit = FitDecayRate(t, e);
    ASSERT_TRUE(fit.converged);
    if (std::abs(fit.k - k) <= 1.96 * fit.k_se) ++covered;
  }
  std::printf("measured: 95%% intervals covered the true rate in %d of %d fits\n", covered, seeds);
  EXPECT_GE(covered, 0.91 * seeds);
  EXPECT_LE(covered, 0.99 * seeds);
}

TEST(RateFit, FitsAFloorWhereOneIsSet) {
  std::vector<double> t, e;
  for (int i = 0; i <= 400; ++i) {
    t.push_back(0.01 * i);
    e.push_back(1e-3 * std::exp(-1.5 * t.back()) + 2e-6);
  }
  RateFitOptions options;
  options.with_floor = true;
  const RateFit fit = FitDecayRate(t, e, options);
  EXPECT_NEAR(fit.k, 1.5, 1e-6);
  EXPECT_NEAR(fit.floor, 2e-6, 1e-10);
  EXPECT_LT(FitDecayRate(t, e).k, 1.45);  // without the floor the rate is biased low (1.40)
}

TEST(RateFit, OnS1WithAnExactModelTheRateIsTheRealisedDiscreteOne) {
  const Scenario s1 = LoadScenario("S1");
  RunOptions options;
  options.record_series = true;
  const ScenarioResult result = RunScenario(s1, options);
  ASSERT_TRUE(result.metrics.singular_interval_s.has_value());
  const double exit = result.metrics.singular_interval_s->second;
  std::vector<double> t, e;
  for (const SeriesRow& r : result.series) {
    if (r.t >= exit + 0.1 && r.t <= exit + 0.6) {
      t.push_back(r.t);
      e.push_back(r.ee_position_error.norm());
    }
  }
  const RateFit fit = FitDecayRate(t, e);
  const double realised = RealisedRate(s1.planner.k_e[0], s1.control_period);
  std::printf("measured: S1 identified rate %.5f +- %.5f /s, realised discrete rate %.5f /s\n", fit.k, fit.k_se, realised);
  EXPECT_NEAR(fit.k, realised, 0.01 * realised);
  EXPECT_NEAR(GainForRate(realised, s1.control_period), s1.planner.k_e[0], 1e-12);
}

}  // namespace
}  // namespace dasr::analysis
