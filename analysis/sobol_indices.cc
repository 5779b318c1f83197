#include "analysis/sobol_indices.h"

#include <algorithm>
#include <cmath>

#include "campaign/sampling_design.h"
#include "common/counter_rng.h"

namespace dasr::analysis {
namespace {

// Every input's indices over the rows `pick` (indices into f_a etc.).
struct Point {
  double first = 0.0, total = 0.0;
};

std::vector<Point> Indices(const std::vector<double>& f_a, const std::vector<double>& f_b, const std::vector<std::vector<double>>& f_ab,
                           const std::vector<std::size_t>& pick) {
  const double n = static_cast<double>(pick.size());
  double mean = 0.0;
  for (const std::size_t k : pick) mean += (f_a[k] + f_b[k]) / (2 * n);
  double variance = 0.0;
  for (const std::size_t k : pick) variance += ((f_a[k] - mean) * (f_a[k] - mean) + (f_b[k] - mean) * (f_b[k] - mean)) / (2 * n - 1);
  std::vector<Point> out(f_ab.size());
  for (std::size_t j = 0; j < f_ab.size(); ++j) {
    double first = 0.0, total = 0.0;
    for (const std::size_t k : pick) {
      first += (f_b[k] - mean) * (f_ab[j][k] - f_a[k]);  // centred: the same expectation, far less variance
      total += (f_a[k] - f_ab[j][k]) * (f_a[k] - f_ab[j][k]);
    }
    out[j] = {first / n / variance, total / (2 * n) / variance};
  }
  return out;
}

double Percentile(std::vector<double> x, double q) {
  std::sort(x.begin(), x.end());
  const double at = q * static_cast<double>(x.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(at));
  const std::size_t hi = std::min(lo + 1, x.size() - 1);
  return x[lo] + (at - static_cast<double>(lo)) * (x[hi] - x[lo]);
}

}  // namespace

SobolIndices EstimateSobolIndices(const std::vector<double>& f_a, const std::vector<double>& f_b,
                                  const std::vector<std::vector<double>>& f_ab, const std::vector<std::string>& inputs,
                                  double confidence, int bootstrap, std::uint64_t seed) {
  SobolIndices s;
  s.rows = static_cast<std::int64_t>(f_a.size());
  const auto finite = [](const std::vector<double>& v) { return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); }); };
  bool all_finite = finite(f_a) && finite(f_b);
  for (const std::vector<double>& v : f_ab) all_finite = all_finite && finite(v);
  if (!all_finite) {
    s.undefined = "a trial did not finish or its value is not finite";
    return s;
  }
  if (f_a.size() < 2) {
    s.undefined = "fewer than two rows";
    return s;
  }
  std::vector<std::size_t> all(f_a.size());
  for (std::size_t k = 0; k < all.size(); ++k) all[k] = k;
  const double n = static_cast<double>(all.size());
  double mean = 0.0;
  for (std::size_t k = 0; k < all.size(); ++k) mean += (f_a[k] + f_b[k]) / (2 * n);
  for (std::size_t k = 0; k < all.size(); ++k) s.variance += ((f_a[k] - mean) * (f_a[k] - mean) + (f_b[k] - mean) * (f_b[k] - mean)) / (2 * n - 1);
  if (!(s.variance > 0.0)) {
    s.undefined = "the output does not vary";
    return s;
  }
  const std::vector<Point> estimate = Indices(f_a, f_b, f_ab, all);
  std::vector<std::vector<double>> firsts(f_ab.size()), totals(f_ab.size());
  std::vector<std::size_t> pick(all.size());
  for (int b = 0; b < bootstrap; ++b) {
    const CounterRng rng(seed, "sobol.bootstrap", static_cast<std::uint64_t>(b));
    for (std::size_t k = 0; k < pick.size(); ++k) pick[k] = static_cast<std::size_t>(rng.Bits(k) % pick.size());
    const std::vector<Point> p = Indices(f_a, f_b, f_ab, pick);
    for (std::size_t j = 0; j < p.size(); ++j) {
      if (std::isfinite(p[j].first)) firsts[j].push_back(p[j].first);
      if (std::isfinite(p[j].total)) totals[j].push_back(p[j].total);
    }
  }
  const double tail = 0.5 * (1.0 - confidence);
  for (std::size_t j = 0; j < f_ab.size(); ++j) {
    SobolIndex x;
    x.input = j < inputs.size() ? inputs[j] : "input " + std::to_string(j);
    x.first = estimate[j].first;
    x.total = estimate[j].total;
    const bool intervals = !firsts[j].empty() && !totals[j].empty();
    x.first_lower = intervals ? Percentile(firsts[j], tail) : NAN;
    x.first_upper = intervals ? Percentile(firsts[j], 1.0 - tail) : NAN;
    x.total_lower = intervals ? Percentile(totals[j], tail) : NAN;
    x.total_upper = intervals ? Percentile(totals[j], 1.0 - tail) : NAN;
    s.inputs.push_back(std::move(x));
  }
  return s;
}

std::vector<SobolIndices> CampaignSobolIndices(const Campaign& campaign, const std::vector<Ledger::Row>& rows, double confidence) {
  const std::int64_t n = campaign.design ? campaign.design->saltelli_rows() : 0;
  const std::size_t m = campaign.inputs.inputs().size();
  if (n == 0 || static_cast<std::int64_t>(rows.size()) != n * static_cast<std::int64_t>(m + 2)) return {};
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (rows[i].trial != static_cast<std::int64_t>(i)) return {};  // not every trial is recorded
  }
  std::vector<std::string> names;
  for (const Input& in : campaign.inputs.inputs()) names.push_back(in.law.name);
  std::vector<SobolIndices> out;
  for (std::size_t r = 0; r < campaign.requirements.size(); ++r) {
    const auto margin = [&](std::int64_t trial) { return Ledger::MarginsOf(campaign, rows[static_cast<std::size_t>(trial)])[r]; };
    std::vector<double> f_a, f_b;
    std::vector<std::vector<double>> f_ab(m);
    for (std::int64_t k = 0; k < n; ++k) {
      f_a.push_back(margin(k));
      f_b.push_back(margin(n + k));
      for (std::size_t j = 0; j < m; ++j) f_ab[j].push_back(margin(static_cast<std::int64_t>(j + 2) * n + k));
    }
    SobolIndices s = EstimateSobolIndices(f_a, f_b, f_ab, names, confidence, 1000, campaign.seed);
    s.output = campaign.requirements[r].text;
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace dasr::analysis
