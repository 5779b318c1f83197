#pragma once

#include <optional>
#include <string>
#include <vector>

#include "scenario/metrics.h"

namespace dasr {

/// One numeric trial metric, from the table DASR_SCENARIO_METRICS (scenario/metrics.h): its name (the
/// key of `dasr scenario --json`, with the singular interval as the two columns singular_start_s and
/// singular_end_s), unit, label and how to read it. The one list that requirements, the campaign
/// database, exports, retention and reports all use.
struct MetricDef {
  const char* name;
  const char* unit;   ///< for people: "m", "deg", "s", "N s", "rad/s", "1/s", "kg m", "1"; "N s, N m s" for a
                      ///< norm over linear [N s] and angular [N m s] momentum together
  const char* label;  ///< a short description
  double (*get)(const ScenarioMetrics&);  ///< NaN where the metric does not exist (no singular interval)
};

/// Every numeric table entry in table order (text metrics are in TextMetrics()).
const std::vector<MetricDef>& NumericMetrics();

/// One text trial metric (base_hold_end, the rate windows' reasons): a TEXT column of the ledger.
struct TextMetricDef {
  const char* name;
  const char* label;
  const std::string& (*get)(const ScenarioMetrics&);
};
/// Every text table entry in table order (the order of Ledger::Row::texts).
const std::vector<TextMetricDef>& TextMetrics();
/// Its position in TextMetrics(), or -1.
int TextMetricIndex(const std::string& name);
/// The metric called `name`, or nullptr.
const MetricDef* FindMetric(const std::string& name);
/// Its position in NumericMetrics() (the column order of ledger rows), or -1.
int MetricIndex(const std::string& name);

}  // namespace dasr
