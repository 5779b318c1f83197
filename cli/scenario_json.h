#pragma once

#include <string>

#include "scenario/run_scenario.h"

namespace dasr {

/// The one JSON object `dasr scenario --json` prints (keys: README "dasr scenario").
std::string ScenarioResultJson(const std::string& scenario_name, const ScenarioResult& result);

}  // namespace dasr
