// Anytime-valid evidence and bounds on a Bernoulli rate (analysis/sequential.h): against closed
// forms and a quadrature that share nothing with Boost's incomplete beta, and, by simulation, the
// promise itself: a stop rule built on them proves a false claim in at most 1 - confidence of
// campaigns however often it looks, where the repeated fixed-n Clopper-Pearson rule does not.
#include "analysis/sequential.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <tuple>
#include <utility>
#include <vector>

#include "analysis/statistics.h"

namespace dasr::analysis {
namespace {

// log of the mean over theta uniform on (p0, 1) of (theta / p0)^k ((1 - theta) / (1 - p0))^(n - k),
// by Simpson's rule on 20,000 intervals in log space.
double LogEvidenceByQuadrature(std::int64_t k, std::int64_t n, double p0) {
  const int m = 20000;
  std::vector<double> log_f(m + 1);
  double top = -INFINITY;
  for (int i = 0; i <= m; ++i) {
    const double theta = p0 + (1.0 - p0) * i / m;
    const double up = k * std::log(theta / p0);
    const double down = n - k == 0 ? 0.0 : (theta >= 1.0 ? -INFINITY : (n - k) * std::log((1.0 - theta) / (1.0 - p0)));
    log_f[i] = up + down;
    top = std::max(top, log_f[i]);
  }
  double sum = 0.0;
  for (int i = 0; i <= m; ++i) sum += (i == 0 || i == m ? 1.0 : (i % 2 == 1 ? 4.0 : 2.0)) * std::exp(log_f[i] - top);
  return top + std::log(sum / (3.0 * m));
}

TEST(Sequential, EvidenceWithNoFailuresHasItsClosedForm) {
  // k = n: the mean of (theta / p0)^n over (p0, 1) is (1 - p0^(n+1)) / ((n + 1) p0^n (1 - p0)).
  for (double p0 : {0.5, 0.9, 0.999}) {
    for (std::int64_t n : {1, 10, 34, 500}) {
      const double closed = std::log1p(-std::pow(p0, n + 1)) - std::log(n + 1.0) - n * std::log(p0) - std::log1p(-p0);
      EXPECT_NEAR(LogEvidenceAbove(n, n, p0), closed, 1e-10 * (1.0 + std::abs(closed))) << n << " " << p0;
    }
  }
}

TEST(Sequential, EvidenceEqualsAQuadratureOfTheMixture) {
  for (const auto& [k, n, p0] : std::vector<std::tuple<std::int64_t, std::int64_t, double>>{
           {0, 10, 0.3}, {7, 10, 0.5}, {95, 100, 0.9}, {90, 100, 0.9}, {480, 500, 0.95}, {1, 3, 0.01}}) {
    EXPECT_NEAR(LogEvidenceAbove(k, n, p0), LogEvidenceByQuadrature(k, n, p0), 1e-7) << k << " of " << n << " p0 " << p0;
    EXPECT_NEAR(LogEvidenceBelow(k, n, p0), LogEvidenceByQuadrature(n - k, n, 1.0 - p0), 1e-7) << k << " of " << n;
  }
}

TEST(Sequential, BoundsSitWhereTheEvidenceReachesOneOverAlphaAndAreWiderThanFixedN) {
  const double threshold = std::log(10.0);  // confidence 0.9
  for (const auto& [k, n] : std::vector<std::pair<std::int64_t, std::int64_t>>{{10, 10}, {95, 100}, {500, 1000}, {3, 40}}) {
    const double lower = AnytimeLowerBound(k, n, 0.9), upper = AnytimeUpperBound(k, n, 0.9);
    EXPECT_NEAR(LogEvidenceAbove(k, n, lower), threshold, 1e-6) << k << " of " << n;
    EXPECT_LT(lower, LowerBound(k, n, 0.9));  // the price of looking at every n
    if (k < n) {
      EXPECT_NEAR(LogEvidenceBelow(k, n, upper), threshold, 1e-6) << k << " of " << n;
      EXPECT_GT(upper, UpperBound(k, n, 0.9));
    } else {
      EXPECT_EQ(upper, 1.0);
    }
    const Proportion both = AnytimeInterval(k, n, 0.9);
    EXPECT_NEAR(both.lower, AnytimeLowerBound(k, n, 0.95), 1e-15);
    EXPECT_LE(both.lower, static_cast<double>(k) / n);
    EXPECT_GE(both.upper, static_cast<double>(k) / n);
  }
  EXPECT_EQ(AnytimeLowerBound(0, 50, 0.9), 0.0);
  EXPECT_EQ(AnytimeUpperBound(50, 50, 0.9), 1.0);
}

// Simulated campaigns without physics: trial outcomes Bernoulli(p_true), the claim "met in at
// least p0 at `confidence`" checked every `every` trials up to `max_trials`, stopping at the first
// proof or refutation. Returns the fraction of campaigns that proved the claim.
template <typename Proves, typename Refutes>
double FractionProved(double p_true, std::int64_t every, std::int64_t max_trials, int campaigns, Proves proves, Refutes refutes) {
  std::mt19937_64 rng(20261215);
  std::bernoulli_distribution met(p_true);
  int proved = 0;
  for (int c = 0; c < campaigns; ++c) {
    std::int64_t k = 0;
    for (std::int64_t n = 1; n <= max_trials; ++n) {
      k += met(rng);
      if (n % every != 0) continue;
      if (proves(k, n)) {
        ++proved;
        break;
      }
      if (refutes(k, n)) break;
    }
  }
  return static_cast<double>(proved) / campaigns;
}

TEST(Sequential, TheStopRuleKeepsItsConfidenceUnderRepeatedLooksWhereClopperPearsonDoesNot) {
  const double p0 = 0.9, confidence = 0.9, alpha = 1.0 - confidence, threshold = std::log(1.0 / alpha);
  const int campaigns = 2000;
  const std::int64_t every = 10, max_trials = 2000;
  auto anytime_proves = [&](std::int64_t k, std::int64_t n) { return LogEvidenceAbove(k, n, p0) >= threshold; };
  auto anytime_refutes = [&](std::int64_t k, std::int64_t n) { return LogEvidenceBelow(k, n, p0) >= threshold; };
  auto fixed_proves = [&](std::int64_t k, std::int64_t n) { return LowerBound(k, n, confidence) >= p0; };
  auto fixed_refutes = [&](std::int64_t k, std::int64_t n) { return UpperBound(k, n, confidence) < p0; };
  for (double p_true : {0.9, 0.895}) {  // at the claim's boundary, and just below it: every proof is wrong
    const double anytime = FractionProved(p_true, every, max_trials, campaigns, anytime_proves, anytime_refutes);
    const double fixed = FractionProved(p_true, every, max_trials, campaigns, fixed_proves, fixed_refutes);
    std::printf("measured: true rate %.3f, claim >= %.2f at %.0f%%, a look every %lld of up to %lld trials, %d campaigns: "
                "anytime-valid proves %.4f, repeated Clopper-Pearson %.4f (allowed %.2f)\n",
                p_true, p0, 100 * confidence, static_cast<long long>(every), static_cast<long long>(max_trials), campaigns,
                anytime, fixed, alpha);
    EXPECT_LE(anytime, alpha);
    EXPECT_GT(fixed, alpha);  // today's rule would claim too much
  }
  // And it is not vacuous: a rate clearly above the claim is proved in nearly every campaign.
  const double power = FractionProved(0.97, every, max_trials, campaigns, anytime_proves, anytime_refutes);
  std::printf("measured: true rate 0.970: anytime-valid proves %.4f\n", power);
  EXPECT_GT(power, 0.95);
}

}  // namespace
}  // namespace dasr::analysis
