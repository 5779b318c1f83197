#include "scenario/metrics.h"

namespace dasr {

namespace {
void SetUnrun(double* x) { *x = std::numeric_limits<double>::quiet_NaN(); }
void SetUnrun(MetricInterval* x) { x->reset(); }
void SetUnrun(long long* x) { *x = 0; }
void SetUnrun(std::string* x) { *x = "not_run"; }
}  // namespace

ScenarioMetrics UnrunMetrics() {
  ScenarioMetrics m;
  ForEachMetric(m, [](const MetricInfo&, auto& field) { SetUnrun(&field); });
  return m;
}

}  // namespace dasr
