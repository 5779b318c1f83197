#pragma once

#include <cstdint>

#include "analysis/statistics.h"

namespace dasr::analysis {

/// Anytime-valid inference on a Bernoulli rate p from k successes in the first n trials: evidence
/// and bounds that keep their error rate however often, and after however many trials, one looks
/// (Robbins' mixture martingales; Howard, Ramdas, McAuliffe & Sekhon 2021). For the sequential
/// stop of `[early_stop]`, where a fixed-n bound (Clopper-Pearson) looked at again and again would
/// claim too much.

/// log M_n for "p > p0" (0 < p0 < 1): M_n = the likelihood ratio of theta against p0 after the n
/// trials, averaged over theta uniform on (p0, 1),
///   M_n = B(k + 1, n - k + 1) I'(k + 1, n - k + 1; p0) / ((1 - p0) p0^k (1 - p0)^(n - k)),
/// I' the complemented regularized incomplete beta. Under any true p <= p0, M_n is a nonnegative
/// supermartingale with M_0 = 1, so by Ville's inequality P(M_n >= 1/alpha for some n) <= alpha.
double LogEvidenceAbove(std::int64_t k, std::int64_t n, double p0);

/// The mirror, for "p < p0": theta uniform on (0, p0). LogEvidenceAbove(n - k, n, 1 - p0).
double LogEvidenceBelow(std::int64_t k, std::int64_t n, double p0);

/// The anytime-valid lower bound at `confidence` c: the p0 where LogEvidenceAbove reaches
/// log(1 / (1 - c)) (it falls as p0 grows), 0 if it does not for any p0. With probability >= c it is
/// below p at every n at once. AnytimeUpperBound(k, n) = 1 - AnytimeLowerBound(n - k, n).
double AnytimeLowerBound(std::int64_t k, std::int64_t n, double confidence);
double AnytimeUpperBound(std::int64_t k, std::int64_t n, double confidence);

/// A two-sided confidence sequence: each side at (1 - c) / 2, so that p stays inside at every n at
/// once with probability >= c. `estimate` is k / n.
Proportion AnytimeInterval(std::int64_t k, std::int64_t n, double confidence);

}  // namespace dasr::analysis
