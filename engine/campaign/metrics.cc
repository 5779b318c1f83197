#include "campaign/metrics.h"

#include <deque>
#include <limits>
#include <string>
#include <type_traits>

namespace dasr {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// `name` kept for the program's lifetime (MetricDef holds const char*). Only called while
// NumericMetrics() builds its table, once (a thread-safe static initialisation).
const char* Keep(std::string name) {
  static std::deque<std::string> kept;
  return kept.emplace_back(std::move(name)).c_str();
}

// "X_interval_s" -> "X" + suffix.
const char* IntervalColumn(const char* interval_name, const char* suffix) {
  const std::string name = interval_name;
  return Keep(name.substr(0, name.rfind("_interval_s")) + suffix);
}

// The ledger columns of the table entry `Member`: one for a number or count, two for an interval,
// none for text.
template <auto Member>
void AddColumns(const MetricInfo& info, std::vector<MetricDef>* out) {
  using T = std::remove_cvref_t<decltype(std::declval<const ScenarioMetrics&>().*Member)>;
  if constexpr (std::is_same_v<T, double>) {
    out->push_back({info.name, info.unit, info.label, [](const ScenarioMetrics& m) { return m.*Member; }});
  } else if constexpr (std::is_same_v<T, long long>) {
    out->push_back({info.name, info.unit, info.label, [](const ScenarioMetrics& m) { return static_cast<double>(m.*Member); }});
  } else if constexpr (std::is_same_v<T, MetricInterval>) {
    out->push_back({IntervalColumn(info.name, "_start_s"), info.unit, info.label,
                    [](const ScenarioMetrics& m) { return (m.*Member) ? (m.*Member)->first : kNaN; }});
    out->push_back({IntervalColumn(info.name, "_end_s"), info.unit, info.label,
                    [](const ScenarioMetrics& m) { return (m.*Member) ? (m.*Member)->second : kNaN; }});
  } else {
    static_assert(std::is_same_v<T, std::string>, "a metric is a double, a long long, a MetricInterval or a std::string");
  }
}

}  // namespace

const std::vector<MetricDef>& NumericMetrics() {
  static const std::vector<MetricDef> metrics = [] {
    std::vector<MetricDef> out;
#define DASR_METRIC_COLUMNS(name, type, phase, rule, sample, unit, label) \
  AddColumns<&ScenarioMetrics::name>(MetricInfo{#name, unit, label}, &out);
    DASR_SCENARIO_METRICS(DASR_METRIC_COLUMNS)
#undef DASR_METRIC_COLUMNS
    return out;
  }();
  return metrics;
}

const MetricDef* FindMetric(const std::string& name) {
  for (const MetricDef& m : NumericMetrics()) {
    if (name == m.name) return &m;
  }
  return nullptr;
}

int MetricIndex(const std::string& name) {
  const MetricDef* m = FindMetric(name);
  return m == nullptr ? -1 : static_cast<int>(m - NumericMetrics().data());
}

}  // namespace dasr
