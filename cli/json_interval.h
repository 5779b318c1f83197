#pragma once

#include <nlohmann/json.hpp>

namespace dasr {

/// An estimate with its interval, as `dasr stats --json` and `dasr fit --json` write every one:
/// {"estimate", "lower", "upper"} (a non-finite value is written as null).
inline nlohmann::ordered_json IntervalJson(double estimate, double lower, double upper) {
  return {{"estimate", estimate}, {"lower", lower}, {"upper", upper}};
}

}  // namespace dasr
