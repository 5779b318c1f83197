#include "reports/report_data.h"

#include <algorithm>
#include <cmath>

#include "analysis/statistics.h"

namespace dasr {

bool WantsLogAxis(const std::vector<double>& values) {
  if (values.empty()) return false;
  const auto [lo, hi] = std::minmax_element(values.begin(), values.end());
  return *lo > 0 && *hi / *lo >= 100.0;
}

Histogram MakeHistogram(const std::vector<double>& values, bool log_x) {
  Histogram h;
  if (values.empty()) return h;
  auto to = [&](double x) { return log_x ? std::log10(x) : x; };
  auto from = [&](double u) { return log_x ? std::pow(10.0, u) : u; };
  const auto [min_it, max_it] = std::minmax_element(values.begin(), values.end());
  double lo = to(*min_it), hi = to(*max_it);
  const double n = static_cast<double>(values.size());
  int bins = std::clamp(static_cast<int>(std::ceil(2.0 * std::cbrt(n))), 5, 40);
  if (!(hi > lo)) lo -= 0.5, hi += 0.5, bins = 1;
  const double width = (hi - lo) / bins;
  for (int i = 0; i <= bins; ++i) h.edges.push_back(from(lo + i * width));
  h.edges.back() = from(hi);
  h.counts.assign(bins, 0);
  for (const double x : values) {
    const int i = std::clamp(static_cast<int>((to(x) - lo) / width), 0, bins - 1);
    ++h.counts[i];
  }
  return h;
}

std::vector<EcdfVertex> EmpiricalCdf(std::vector<double> values, double confidence, int max_steps) {
  std::vector<EcdfVertex> out;
  if (values.empty()) return out;
  std::sort(values.begin(), values.end());
  const std::int64_t n = static_cast<std::int64_t>(values.size());
  const double eps = analysis::DkwHalfWidth(n, confidence);
  const std::int64_t stride = std::max<std::int64_t>(1, (n + max_steps - 1) / max_steps);
  auto vertex = [&](double x, double f) {
    out.push_back({x, f, std::max(0.0, f - eps), std::min(1.0, f + eps)});
  };
  double before = 0.0;
  for (std::int64_t i = stride - 1;; i += stride) {
    const std::int64_t k = std::min(i, n - 1);  // the last step always reaches F = 1
    const double f = static_cast<double>(k + 1) / static_cast<double>(n);
    vertex(values[k], before);
    vertex(values[k], f);
    before = f;
    if (k == n - 1) break;
  }
  return out;
}

double SortedQuantile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return std::nan("");
  const double h = q * static_cast<double>(sorted.size() - 1);
  const std::size_t i = static_cast<std::size_t>(std::floor(h));
  if (i + 1 >= sorted.size()) return sorted.back();
  return sorted[i] + (h - static_cast<double>(i)) * (sorted[i + 1] - sorted[i]);
}

Envelope MakeEnvelope(const std::vector<Trace>& traces, int points) {
  Envelope e;
  double end = 0.0;
  for (const Trace& tr : traces) {
    if (!tr.t.empty()) end = std::max(end, tr.t.back());
  }
  if (traces.empty() || points < 2 || !(end > 0)) return e;
  std::vector<std::size_t> cursor(traces.size(), 0);
  std::vector<double> at;
  for (int p = 0; p < points; ++p) {
    const double t = end * p / (points - 1);
    at.clear();
    for (std::size_t k = 0; k < traces.size(); ++k) {
      const Trace& tr = traces[k];
      if (tr.t.size() < 2 || t > tr.t.back() + 1e-9 * end || t < tr.t.front()) continue;
      std::size_t& i = cursor[k];
      while (i + 1 < tr.t.size() && tr.t[i + 1] < t) ++i;
      if (i + 1 == tr.t.size()) {
        at.push_back(tr.y[i]);
      } else {
        const double w = (t - tr.t[i]) / (tr.t[i + 1] - tr.t[i]);
        at.push_back(tr.y[i] + std::clamp(w, 0.0, 1.0) * (tr.y[i + 1] - tr.y[i]));
      }
    }
    if (at.empty()) continue;
    std::sort(at.begin(), at.end());
    e.t.push_back(t);
    e.p05.push_back(SortedQuantile(at, 0.05));
    e.median.push_back(SortedQuantile(at, 0.5));
    e.p95.push_back(SortedQuantile(at, 0.95));
    e.count.push_back(static_cast<int>(at.size()));
  }
  return e;
}

}  // namespace dasr
