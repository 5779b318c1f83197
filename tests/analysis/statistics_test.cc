// Statistics against tabled values and closed forms.
#include "analysis/statistics.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <utility>
#include <vector>

namespace dasr::analysis {
namespace {

TEST(ClopperPearson, MatchesTabledIntervals) {
  // Exact 95% intervals (e.g. Clopper & Pearson 1934; any exact-binomial table).
  Proportion r = ClopperPearson(0, 10, 0.95);
  EXPECT_DOUBLE_EQ(r.lower, 0.0);
  EXPECT_NEAR(r.upper, 0.30850, 5e-5);
  r = ClopperPearson(5, 10, 0.95);
  EXPECT_NEAR(r.lower, 0.18709, 5e-5);
  EXPECT_NEAR(r.upper, 0.81291, 5e-5);
  r = ClopperPearson(10, 10, 0.95);
  EXPECT_NEAR(r.lower, 0.69150, 5e-5);
  EXPECT_DOUBLE_EQ(r.upper, 1.0);
}

TEST(ClopperPearson, ZeroFailuresGiveTheClosedFormLowerBound) {
  for (std::int64_t n : {10, 22, 100, 1000}) {
    EXPECT_NEAR(LowerBound(n, n, 0.9), std::pow(0.1, 1.0 / n), 1e-12) << n;  // (1 - c)^(1/N)
  }
  EXPECT_EQ(TrialsNeeded(0.99, 0.9), 230);  // ln 0.1 / ln 0.99 = 229.1
  EXPECT_EQ(TrialsNeeded(0.9, 0.95), 29);
}

// The one-sided upper bound against the two-sided interval at 2c - 1 (one tail each) and against
// the lower bound of the failures (the interval of k of n mirrored is that of n - k of n).
TEST(ClopperPearson, OneSidedUpperBoundMirrorsTheLowerBound) {
  constexpr double kTol = 1e-12;
  for (const double c : {0.8, 0.9, 0.99}) {
    for (const auto& [k, n] : {std::pair<std::int64_t, std::int64_t>{0, 10}, {3, 10}, {9, 10}, {998, 1000}, {50, 64}}) {
      EXPECT_NEAR(UpperBound(k, n, c), ClopperPearson(k, n, 2 * c - 1).upper, kTol) << k << "/" << n << " at " << c;
      EXPECT_NEAR(UpperBound(k, n, c), 1 - LowerBound(n - k, n, c), kTol) << k << "/" << n << " at " << c;
    }
    EXPECT_EQ(UpperBound(10, 10, c), 1.0);
    EXPECT_EQ(UpperBound(0, 0, c), 1.0);
  }
}

// The search against the closed form from no trials, and minimality everywhere.
TEST(ClopperPearson, MoreSuccessesNeededIsTheFewestThatProve) {
  for (const double c : {0.8, 0.9, 0.95}) {
    for (const double p : {0.5, 0.9, 0.95, 0.99, 0.999}) {
      EXPECT_EQ(MoreSuccessesNeeded(0, 0, p, c), TrialsNeeded(p, c)) << p << " at " << c;
      for (const auto& [k, n] : {std::pair<std::int64_t, std::int64_t>{9, 10}, {64, 64}, {998, 1000}, {1, 5}}) {
        const std::int64_t m = MoreSuccessesNeeded(k, n, p, c);
        EXPECT_GE(LowerBound(k + m, n + m, c), p) << k << "/" << n << " + " << m;
        if (m > 0) {
          EXPECT_LT(LowerBound(k + m - 1, n + m - 1, c), p) << k << "/" << n << " + " << m - 1;
        }
      }
    }
  }
  EXPECT_EQ(MoreSuccessesNeeded(230, 230, 0.99, 0.9), 0);
}

TEST(OrderStatistics, MedianIntervalOfOneHundred) {
  // The classic distribution-free 95% interval for the median of n = 100 is (x_(40), x_(61)).
  std::vector<double> x(100);
  for (int i = 0; i < 100; ++i) x[i] = 100 - i;  // the values are their own ranks, shuffled order
  const QuantileInterval r = OrderStatisticInterval(x, 0.5, 0.95);
  EXPECT_EQ(r.lower_rank, 40);
  EXPECT_EQ(r.upper_rank, 61);
  EXPECT_EQ(r.lower, 40.0);
  EXPECT_EQ(r.upper, 61.0);
}

TEST(StudentT, IntervalOfAKnownSample) {
  // x = 1..10: mean 5.5, s = 3.02765, t_{0.975, 9} = 2.26216 -> half-width 2.16585.
  std::vector<double> x;
  for (int i = 1; i <= 10; ++i) x.push_back(i);
  const MeanInterval r = StudentT(x, 0.95);
  EXPECT_DOUBLE_EQ(r.mean, 5.5);
  EXPECT_NEAR(r.sd, 3.0276504, 1e-6);
  EXPECT_NEAR(r.upper - r.mean, 2.1658506, 1e-6);
}

TEST(Dkw, BandCoversTheTrueCdfAtLeastAtTheStatedRate) {
  // Uniform samples: F(x) = x. sup |F_n - F| is reached at a sample, just before or after its step.
  const int repetitions = 400, n = 64;
  const double c = 0.9, eps = DkwHalfWidth(n, c);
  EXPECT_NEAR(eps, std::sqrt(std::log(20.0) / 128.0), 1e-15);
  int covered = 0;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int r = 0; r < repetitions; ++r) {
    std::vector<double> x(n);
    for (double& v : x) v = u(rng);
    std::sort(x.begin(), x.end());
    double sup = 0;
    for (int i = 0; i < n; ++i) sup = std::max({sup, std::abs((i + 1.0) / n - x[i]), std::abs(1.0 * i / n - x[i])});
    covered += sup <= eps;
  }
  std::printf("measured: the %.0f%% DKW band (half-width %.4f) covered the true CDF in %d of %d samples of %d\n", 100 * c, eps,
              covered, repetitions, n);
  // A conservative band: at least the stated rate, less 3 binomial standard deviations.
  EXPECT_GE(covered, c * repetitions - 3 * std::sqrt(repetitions * c * (1 - c)));
}

TEST(Spearman, RanksNotValues) {
  const std::vector<double> x = {1, 2, 3, 4, 5}, y = {1, 4, 9, 16, 100}, z = {5, 4, 3, 2, 1};
  EXPECT_DOUBLE_EQ(Spearman(x, y), 1.0);
  EXPECT_DOUBLE_EQ(Spearman(x, z), -1.0);
  EXPECT_NEAR(Spearman({1, 2, 3, 4}, {1, 3, 2, 4}), 0.8, 1e-12);  // 1 - 6*2/(4*15)
  EXPECT_TRUE(std::isnan(Spearman(x, {1, 1, 1, 1, 1})));
}

}  // namespace
}  // namespace dasr::analysis
