#include "analysis/early_stop.h"

#include <cmath>
#include <fmt/format.h>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "analysis/sequential.h"
#include "campaign/campaign.h"

namespace dasr::analysis {
namespace {

// Each trial's outcome as it arrives; the complete prefix [0, known_) summed as it grows, and only
// the outcomes past it kept (memory in the trials out of order, not in the campaign's trial count).
class AnytimeStopRule final : public StopRule {
 public:
  explicit AnytimeStopRule(const Campaign& c) : c_(c), next_(c.early_stop.check_every) {}

  void Record(std::int64_t index, bool pass, bool met) override {
    if (index >= known_) ahead_[index] = {pass, met};
  }

  std::int64_t Check(std::string* reason) override {
    while (next_ <= c_.trials) {
      for (; known_ < next_; ++known_) {  // extend the complete prefix and its running sums
        const auto it = ahead_.find(known_);
        if (it == ahead_.end()) return -1;
        passed_ += it->second.first;
        met_count_ += it->second.second;
        ahead_.erase(it);
      }
      const std::int64_t n = next_;
      next_ += c_.early_stop.check_every;
      if (Decide(n, reason)) return n;
    }
    return -1;
  }

 private:
  // Whether the first n trials (passed_ passes, met_count_ meeting the requirement) settle it, by
  // anytime-valid evidence (sequential.h): a stop at any look errs with probability <= 1 - confidence.
  bool Decide(std::int64_t n, std::string* reason) const {
    const EarlyStop& e = c_.early_stop;
    if (e.pass_rate_width > 0) {
      const Proportion rate = AnytimeInterval(passed_, n, e.confidence);
      if (rate.upper - rate.lower < e.pass_rate_width) {
        *reason = fmt::format("pass-rate interval [{:.4f}, {:.4f}] (anytime-valid) narrower than {} after {} trials", rate.lower,
                              rate.upper, e.pass_rate_width, n);
        return true;
      }
    }
    if (e.requirement < 0) return false;
    const std::string& text = c_.requirements[e.requirement].text;
    const double threshold = -std::log1p(-e.confidence);  // log(1 / alpha), Ville's inequality
    if (LogEvidenceAbove(met_count_, n, e.at_least) >= threshold) {
      *reason = fmt::format("proved after {} trials: '{}' met in at least {:.4f} of cases at {:.0f}% confidence (anytime-valid)", n,
                            text, AnytimeLowerBound(met_count_, n, e.confidence), 100 * e.confidence);
      return true;
    }
    if (LogEvidenceBelow(met_count_, n, e.at_least) >= threshold) {
      *reason = fmt::format("refuted after {} trials: '{}' met in at most {:.4f} of cases at {:.0f}% confidence (anytime-valid)", n,
                            text, AnytimeUpperBound(met_count_, n, e.confidence), 100 * e.confidence);
      return true;
    }
    return false;
  }

  const Campaign& c_;
  std::map<std::int64_t, std::pair<bool, bool>> ahead_;  // (pass, met) of recorded trials >= known_
  std::int64_t next_, known_ = 0;
  std::int64_t passed_ = 0, met_count_ = 0;  // over trials [0, known_)
};

}  // namespace

std::unique_ptr<StopRule> MakeEarlyStopRule(const Campaign& campaign) {
  return std::make_unique<AnytimeStopRule>(campaign);
}

}  // namespace dasr::analysis
