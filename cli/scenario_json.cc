#include "cli/scenario_json.h"

#include <nlohmann/json.hpp>
#include <type_traits>

namespace dasr {

std::string ScenarioResultJson(const std::string& scenario_name, const ScenarioResult& result) {
  nlohmann::ordered_json j;
  j["scenario"] = scenario_name;
  j["planner"] = result.planner;
  j["outcome"] = ToString(result.outcome);
  if (!result.message.empty()) j["message"] = result.message;
  // Every metric of the table (scenario/metrics.h), its name the key: the counts first, then the rest
  // in table order. Non-finite numbers print as null; an absent interval is null.
  ForEachMetric(result.metrics, [&j](const MetricInfo& info, const auto& value) {
    if constexpr (std::is_same_v<std::decay_t<decltype(value)>, long long>) j[info.name] = value;
  });
  ForEachMetric(result.metrics, [&j](const MetricInfo& info, const auto& value) {
    using T = std::decay_t<decltype(value)>;
    if constexpr (std::is_same_v<T, MetricInterval>) {
      j[info.name] = value ? nlohmann::ordered_json{value->first, value->second} : nlohmann::ordered_json(nullptr);
    } else if constexpr (!std::is_same_v<T, long long>) {
      j[info.name] = value;
    }
  });
  return j.dump(2);
}

}  // namespace dasr
