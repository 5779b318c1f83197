#pragma once

#include <optional>
#include <string>
#include <vector>

#include "scenario/run_scenario.h"

namespace dasr {

/// One numeric trial metric: its name (the key of `dasr scenario --json`, with the singular
/// interval as two columns) and how to read it. The one list that requirements, the campaign
/// database, exports and retention all use.
struct MetricDef {
  const char* name;
  double (*get)(const ScenarioMetrics&);  ///< NaN where the metric does not exist (no singular interval)
};

const std::vector<MetricDef>& NumericMetrics();
/// The metric called `name`, or nullptr.
const MetricDef* FindMetric(const std::string& name);
/// Its position in NumericMetrics() (the column order of ledger rows), or -1.
int MetricIndex(const std::string& name);

}  // namespace dasr
