#pragma once

#include <string>

#include "scenario/scenario.h"

namespace dasr {

/// What `dasr params [SCENARIO]` and `dasr run --list-parameters` print: the parameter table (every
/// parameter a campaign may disperse: pattern, SI unit, size, what it changes, meaning), then each
/// parameter's nominal value in `scenario`, index by index ([i] counted from 0), in SI units; a
/// parameter the scenario does not have says why. Vectors flat, a 3x3 inertia column by column.
std::string FormatParameters(const Scenario& scenario);

}  // namespace dasr
