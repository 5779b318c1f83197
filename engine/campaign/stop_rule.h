#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

namespace dasr {

struct Campaign;

/// A campaign's early-stop rule, as the coordinator sees it: it is told each trial's outcome (in
/// any order, each trial once) and asked whether the campaign may stop. The coordinator calls it
/// only for a campaign with `[early_stop]` run whole (not as a shard), from one thread.
/// analysis/early_stop.h holds the rule dasr uses (Clopper-Pearson bounds on complete prefixes).
class StopRule {
 public:
  virtual ~StopRule() = default;
  /// Trial `index` (0 <= index < trials) passed or not, and met the watched requirement or not.
  virtual void Record(std::int64_t index, bool pass, bool met) = 0;
  /// The trial count n at which the campaign stops (trials >= n are not part of it), with why in
  /// *reason; or -1 to go on. Once it has returned n >= 0 it is not asked again.
  virtual std::int64_t Check(std::string* reason) = 0;
};

/// Makes the stop rule of a campaign; the campaign outlives the rule.
using StopRuleFactory = std::function<std::unique_ptr<StopRule>(const Campaign&)>;

}  // namespace dasr
