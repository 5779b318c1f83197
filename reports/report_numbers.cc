#include "reports/report_numbers.h"

#include <cmath>
#include <cstdlib>
#include <fmt/format.h>

#include "reports/report_figures.h"

namespace dasr {
namespace {

bool Integral(double x) { return std::abs(x) < 1e15 && x == std::floor(x); }

// Whether `shown` (x as printed, read back) reads against every requirement on `metric` as x does.
bool ReadsAsItIs(double x, double shown, const std::string& metric, const std::vector<Requirement>& requirements) {
  for (const Requirement& r : requirements) {
    if (r.metric != metric) continue;
    if (r.Holds(shown) != r.Holds(x) || ((shown == r.value) != (x == r.value))) return false;
  }
  return true;
}

}  // namespace

std::string FormatNumber(double x) {
  if (!std::isfinite(x)) return "-";
  if (Integral(x)) return fmt::format("{:.0f}", x);
  if (std::abs(x) >= 1e4 && std::abs(x) < 1e15) return fmt::format("{:.1f}", x);
  return fmt::format("{:.4g}", x);
}

std::string FormatAgainst(double x, const std::string& metric, const std::vector<Requirement>& requirements) {
  const std::string plain = FormatNumber(x);
  if (!std::isfinite(x) || ReadsAsItIs(x, std::strtod(plain.c_str(), nullptr), metric, requirements)) return plain;
  for (int digits = 5; digits < 17; ++digits) {
    const std::string s = fmt::format("{:.{}g}", x, digits);
    if (ReadsAsItIs(x, std::strtod(s.c_str(), nullptr), metric, requirements)) return s;
  }
  return fmt::format("{:.17g}", x);  // read back exactly
}

std::string WithUnit(const std::string& metric) {
  const std::string unit = MetricUnit(metric);
  return unit.empty() ? metric : metric + " [" + unit + "]";
}

}  // namespace dasr
