#include "campaign/metrics.h"

#include <deque>
#include <limits>
#include <string>
#include <type_traits>

namespace dasr {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// `name` kept for the program's lifetime (MetricDef holds const char*). Only called while
// AllColumns() builds its tables, once (a thread-safe static initialisation).
const char* Keep(std::string name) {
  static std::deque<std::string> kept;
  return kept.emplace_back(std::move(name)).c_str();
}

// "X_interval_s" -> "X" + suffix.
const char* IntervalColumn(const char* interval_name, const char* suffix) {
  const std::string name = interval_name;
  return Keep(name.substr(0, name.rfind("_interval_s")) + suffix);
}

// The ledger columns of the table entry `Member`: one numeric column for a number or count, two for
// an interval, one text column for text.
template <auto Member>
void AddColumns(const MetricInfo& info, std::vector<MetricDef>* out, std::vector<TextMetricDef>* texts) {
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
    texts->push_back({info.name, info.label, [](const ScenarioMetrics& m) -> const std::string& { return m.*Member; }});
  }
}

struct Columns {
  std::vector<MetricDef> numeric;
  std::vector<TextMetricDef> text;
};

const Columns& AllColumns() {
  static const Columns columns = [] {
    Columns out;
#define DASR_METRIC_COLUMNS(name, type, phase, rule, sample, unit, label) \
  AddColumns<&ScenarioMetrics::name>(MetricInfo{#name, unit, label}, &out.numeric, &out.text);
    DASR_SCENARIO_METRICS(DASR_METRIC_COLUMNS)
#undef DASR_METRIC_COLUMNS
    return out;
  }();
  return columns;
}

}  // namespace

const std::vector<MetricDef>& NumericMetrics() { return AllColumns().numeric; }

const std::vector<TextMetricDef>& TextMetrics() { return AllColumns().text; }

int TextMetricIndex(const std::string& name) {
  const std::vector<TextMetricDef>& texts = TextMetrics();
  for (std::size_t i = 0; i < texts.size(); ++i) {
    if (name == texts[i].name) return static_cast<int>(i);
  }
  return -1;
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
