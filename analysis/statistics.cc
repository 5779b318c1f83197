#include "analysis/statistics.h"

#include <algorithm>
#include <boost/math/distributions/beta.hpp>
#include <boost/math/distributions/binomial.hpp>
#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <limits>
#include <numeric>

namespace dasr::analysis {

MeanInterval StudentT(const std::vector<double>& x, double confidence) {
  MeanInterval r;
  r.n = static_cast<std::int64_t>(x.size());
  if (x.empty()) return r;
  r.mean = std::accumulate(x.begin(), x.end(), 0.0) / x.size();
  if (x.size() < 2) {
    r.lower = r.upper = r.mean;
    return r;
  }
  double ss = 0;
  for (double v : x) ss += (v - r.mean) * (v - r.mean);
  r.sd = std::sqrt(ss / (x.size() - 1));
  const boost::math::students_t t(static_cast<double>(x.size() - 1));
  const double half = boost::math::quantile(t, 0.5 + confidence / 2) * r.sd / std::sqrt(static_cast<double>(x.size()));
  r.lower = r.mean - half;
  r.upper = r.mean + half;
  return r;
}

Proportion ClopperPearson(std::int64_t k, std::int64_t n, double confidence) {
  Proportion r;
  if (n <= 0) return r;
  const double alpha = 1 - confidence;
  r.estimate = static_cast<double>(k) / n;
  r.lower = k == 0 ? 0.0 : boost::math::quantile(boost::math::beta_distribution<>(k, n - k + 1), alpha / 2);
  r.upper = k == n ? 1.0 : boost::math::quantile(boost::math::beta_distribution<>(k + 1, n - k), 1 - alpha / 2);
  return r;
}

double LowerBound(std::int64_t k, std::int64_t n, double confidence) {
  if (n <= 0 || k == 0) return 0.0;
  return boost::math::quantile(boost::math::beta_distribution<>(k, n - k + 1), 1 - confidence);
}

double UpperBound(std::int64_t k, std::int64_t n, double confidence) {
  if (n <= 0 || k >= n) return 1.0;
  return boost::math::quantile(boost::math::beta_distribution<>(k + 1, n - k), confidence);
}

std::int64_t MoreSuccessesNeeded(std::int64_t k, std::int64_t n, double p, double confidence, LowerBoundFunction bound) {
  auto enough = [&](std::int64_t m) { return bound(k + m, n + m, confidence) >= p; };
  if (enough(0)) return 0;
  // The bound grows with m towards 1 > p: double m until it suffices, then bisect (enough(hi), not enough(lo)).
  std::int64_t lo = 0, hi = 1;
  while (!enough(hi)) lo = hi, hi *= 2;
  while (hi - lo > 1) {
    const std::int64_t mid = lo + (hi - lo) / 2;
    (enough(mid) ? hi : lo) = mid;
  }
  return hi;
}

std::int64_t TrialsNeeded(double p, double confidence) {
  return static_cast<std::int64_t>(std::ceil(std::log(1 - confidence) / std::log(p)));
}

QuantileInterval OrderStatisticInterval(std::vector<double> x, double q, double confidence) {
  QuantileInterval r;
  const std::int64_t n = static_cast<std::int64_t>(x.size());
  if (n == 0) return r;
  std::sort(x.begin(), x.end());
  r.estimate = x[std::min<std::int64_t>(n - 1, static_cast<std::int64_t>(std::floor(q * (n - 1) + 0.5)))];
  // The number of observations below xi_q is Binomial(n, q): P(X_(l) <= xi_q) = P(B >= l).
  const boost::math::binomial_distribution<> b(static_cast<double>(n), q);
  const double tail = (1 - confidence) / 2;
  std::int64_t l = 0;  // largest l with P(B <= l - 1) <= tail
  while (l + 1 <= n && boost::math::cdf(b, static_cast<double>(l)) <= tail) ++l;
  std::int64_t u = n + 1;  // smallest u with P(B >= u) <= tail
  while (u - 1 >= 1 && 1 - boost::math::cdf(b, static_cast<double>(u - 2)) <= tail) --u;
  r.lower_rank = l;
  r.upper_rank = u;
  r.lower = l >= 1 ? x[l - 1] : -std::numeric_limits<double>::infinity();
  r.upper = u <= n ? x[u - 1] : std::numeric_limits<double>::infinity();
  return r;
}

namespace {

std::vector<double> Ranks(const std::vector<double>& x) {
  std::vector<std::size_t> order(x.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&x](std::size_t a, std::size_t b) { return x[a] < x[b]; });
  std::vector<double> rank(x.size());
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i;
    while (j + 1 < order.size() && x[order[j + 1]] == x[order[i]]) ++j;
    const double average = 0.5 * (i + j) + 1;
    for (std::size_t k = i; k <= j; ++k) rank[order[k]] = average;
    i = j + 1;
  }
  return rank;
}

}  // namespace

double DkwHalfWidth(std::int64_t n, double confidence) {
  return std::sqrt(std::log(2.0 / (1.0 - confidence)) / (2.0 * static_cast<double>(n)));
}

double Spearman(const std::vector<double>& x, const std::vector<double>& y) {
  const std::vector<double> a = Ranks(x), b = Ranks(y);
  const double n = static_cast<double>(a.size());
  const double ma = std::accumulate(a.begin(), a.end(), 0.0) / n, mb = std::accumulate(b.begin(), b.end(), 0.0) / n;
  double sab = 0, saa = 0, sbb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  if (saa == 0 || sbb == 0) return std::numeric_limits<double>::quiet_NaN();
  return sab / std::sqrt(saa * sbb);
}

}  // namespace dasr::analysis
