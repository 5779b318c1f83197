#pragma once

#include <string>
#include <string_view>

#include "scenario/scenario.h"

namespace dasr {

class TomlReader;

/// Parses and validates a scenario file (format: campaigns/scenarios/S1.toml, README "Scenario
/// files"); robot paths inside it are relative to `source`. Throws InputError naming the file, the
/// key and the value.
Scenario ParseScenario(std::string_view text, const std::string& source);

/// Reads a `[plant]` table (README "Scenario files") into `plant`, over what it holds: the keys the
/// table names replace those values. A campaign's `[plant]` table reads the same keys over its base
/// scenario's. Throws InputError naming the file, the key and the value.
void ReadPlantTable(TomlReader& table, PlantOptions* plant);

/// InputError (naming the scenario's source and its planner) unless the scenario's planner makes a
/// controller for it: a plug-in's factory may refuse its options. ParseScenario checks it.
void CheckPlannerAccepts(const Scenario& scenario);

/// Loads a scenario by file path, or by the name of a shipped one ("S1", "S2").
Scenario LoadScenario(const std::string& path_or_name);

/// InputError unless a time series of `scenario` fits in memory (Scenario::kMaxSeriesSteps control
/// periods); `recorder` starts the message, naming what would record it ("--series", "dasr replay").
void DemandSeriesFits(const Scenario& scenario, const std::string& recorder);

}  // namespace dasr
