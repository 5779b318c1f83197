// The campaign-level line fit against a known line and Student-t interval coverage.
#include "analysis/linear_fit.h"

#include <gtest/gtest.h>

#include <random>

namespace dasr::analysis {
namespace {

TEST(LineFit, RecoversAKnownLineAndItsIntervalsCoverAtTheStatedRate) {
  int alpha_covered = 0, beta_covered = 0, band_covered = 0;
  const int seeds = 400;
  for (int seed = 0; seed < seeds; ++seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> gain(0.5, 4.0);
    std::normal_distribution<double> noise(0.0, 0.05);
    std::vector<double> x, y;
    for (int i = 0; i < 50; ++i) {
      x.push_back(gain(rng));
      y.push_back(0.9 * x.back() + 0.1 + noise(rng));
    }
    const LineFit f = FitLine(x, y, 0.9);
    ASSERT_TRUE(f.valid);
    alpha_covered += f.alpha_lower <= 0.9 && 0.9 <= f.alpha_upper;
    beta_covered += f.beta_lower <= 0.1 && 0.1 <= f.beta_upper;
    // The band at x = 0 is beta's interval; at x = 3 it covers the true mean 2.8 like any interval.
    EXPECT_NEAR(f.BandHalfWidth(0.0), f.beta_upper - f.beta, 1e-12);
    band_covered += std::abs(f.alpha * 3.0 + f.beta - 2.8) <= f.BandHalfWidth(3.0);
  }
  std::printf("measured: 90%% intervals covered alpha in %d, beta in %d and the mean at x = 3 in %d of %d fits\n",
              alpha_covered, beta_covered, band_covered, seeds);
  EXPECT_NEAR(alpha_covered, 0.9 * seeds, 4 * std::sqrt(seeds * 0.09));
  EXPECT_NEAR(beta_covered, 0.9 * seeds, 4 * std::sqrt(seeds * 0.09));
  EXPECT_NEAR(band_covered, 0.9 * seeds, 4 * std::sqrt(seeds * 0.09));
  EXPECT_FALSE(FitLine({2, 2, 2, 2}, {1, 2, 3, 4}, 0.9).valid);  // x constant: no slope
}

}  // namespace
}  // namespace dasr::analysis
