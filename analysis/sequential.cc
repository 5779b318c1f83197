#include "analysis/sequential.h"

#include <algorithm>
#include <boost/math/special_functions/beta.hpp>
#include <boost/math/special_functions/gamma.hpp>
#include <cassert>
#include <cmath>
#include <limits>

namespace dasr::analysis {

double LogEvidenceAbove(std::int64_t k, std::int64_t n, double p0) {
  assert(0 <= k && k <= n && p0 > 0.0 && p0 < 1.0);
  const double a = static_cast<double>(k) + 1.0, b = static_cast<double>(n - k) + 1.0;
  const double log_beta = boost::math::lgamma(a) + boost::math::lgamma(b) - boost::math::lgamma(a + b);
  const double tail = boost::math::ibetac(a, b, p0);  // 0 (log -inf) far below p0: no evidence
  return log_beta + std::log(tail) - std::log1p(-p0) - (a - 1.0) * std::log(p0) - (b - 1.0) * std::log1p(-p0);
}

double LogEvidenceBelow(std::int64_t k, std::int64_t n, double p0) { return LogEvidenceAbove(n - k, n, 1.0 - p0); }

double AnytimeLowerBound(std::int64_t k, std::int64_t n, double confidence) {
  if (n <= 0 || k == 0) return 0.0;
  const double threshold = -std::log1p(-confidence);  // log(1 / alpha)
  // LogEvidenceAbove falls as p0 grows: bisect for where it crosses the threshold.
  double lo = 0.0, hi = 1.0;  // evidence(lo) >= threshold (or lo = 0), evidence(hi) < threshold
  for (int i = 0; i < 100 && hi - lo > 1e-12; ++i) {
    const double mid = 0.5 * (lo + hi);
    (LogEvidenceAbove(k, n, mid) >= threshold ? lo : hi) = mid;
  }
  return lo;
}

double AnytimeUpperBound(std::int64_t k, std::int64_t n, double confidence) {
  return 1.0 - AnytimeLowerBound(n - k, n, confidence);
}

Proportion AnytimeInterval(std::int64_t k, std::int64_t n, double confidence) {
  Proportion r;
  r.upper = 1.0;
  if (n <= 0) return r;
  const double one_sided = 1.0 - (1.0 - confidence) / 2.0;
  r.estimate = static_cast<double>(k) / static_cast<double>(n);
  r.lower = AnytimeLowerBound(k, n, one_sided);
  r.upper = AnytimeUpperBound(k, n, one_sided);
  return r;
}

}  // namespace dasr::analysis
