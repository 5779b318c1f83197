#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace dasr::analysis {

/// Mean and sample standard deviation with a two-sided Student-t interval for the mean.
struct MeanInterval {
  double mean = 0, sd = 0, lower = 0, upper = 0;
  std::int64_t n = 0;
};
MeanInterval StudentT(const std::vector<double>& x, double confidence);

/// A two-sided Clopper-Pearson interval for a proportion k / n (exact, from beta quantiles).
struct Proportion {
  double estimate = 0, lower = 0, upper = 0;
};
Proportion ClopperPearson(std::int64_t k, std::int64_t n, double confidence);

/// The one-sided lower Clopper-Pearson bound: "met in at least p of cases with confidence c".
/// With no failures it is (1 - c)^(1/n).
double LowerBound(std::int64_t k, std::int64_t n, double confidence);

/// The one-sided upper Clopper-Pearson bound: "met in at most p of cases with confidence c"
/// (1 for k = n or n <= 0).
double UpperBound(std::int64_t k, std::int64_t n, double confidence);

/// A one-sided lower bound on a proportion from k successes of n at a confidence: LowerBound, or
/// sequential.h's AnytimeLowerBound.
using LowerBoundFunction = double (*)(std::int64_t k, std::int64_t n, double confidence);

/// The fewest further successes m after k of n for the one-sided lower bound of k + m of n + m to
/// reach p (0 < p < 1) at `confidence`: 0 if bound(k, n) >= p already; TrialsNeeded(p, c) for 0 of 0
/// with the Clopper-Pearson bound.
std::int64_t MoreSuccessesNeeded(std::int64_t k, std::int64_t n, double p, double confidence,
                                 LowerBoundFunction bound = LowerBound);

/// Failure-free trials needed to claim "met in at least p with confidence c": ceil(ln(1-c) / ln p).
std::int64_t TrialsNeeded(double p, double confidence);

/// A distribution-free interval for the q-quantile from order statistics: x_(l) <= xi_q <= x_(u)
/// with probability >= confidence (binomial tails, about equal on each side). Ranks are 1-based;
/// lower/upper are -inf/+inf where the sample is too small.
struct QuantileInterval {
  double estimate = 0, lower = 0, upper = 0;
  std::int64_t lower_rank = 0, upper_rank = 0;
};
QuantileInterval OrderStatisticInterval(std::vector<double> x, double q, double confidence);

/// The half-width of the Dvoretzky-Kiefer-Wolfowitz confidence band of an empirical CDF of n
/// samples (Massart's constant): sup |F_n - F| <= sqrt(ln(2 / (1 - confidence)) / (2 n)) with
/// probability >= confidence, whatever the distribution.
double DkwHalfWidth(std::int64_t n, double confidence);

/// Spearman's rank correlation (average ranks for ties); NaN if either side is constant.
double Spearman(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace dasr::analysis
