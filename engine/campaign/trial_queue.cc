#include "campaign/trial_queue.h"

#include <utility>

namespace dasr {

TrialQueue TrialQueue::Shard(std::int64_t end, int k, int n, std::vector<std::int64_t> done) {
  TrialQueue q;
  q.skip_or_list_ = std::move(done);
  q.next_ = k;
  q.end_ = end;
  q.step_ = n;
  return q;
}

TrialQueue TrialQueue::List(std::vector<std::int64_t> indices) {
  TrialQueue q;
  q.listed_ = true;
  q.skip_or_list_ = std::move(indices);
  return q;
}

std::optional<std::int64_t> TrialQueue::Next(std::int64_t stop_at) {
  if (listed_) {
    if (at_ == skip_or_list_.size() || skip_or_list_[at_] >= stop_at) return std::nullopt;
    return skip_or_list_[at_++];
  }
  for (; next_ < end_ && next_ < stop_at; next_ += step_) {
    while (at_ < skip_or_list_.size() && skip_or_list_[at_] < next_) ++at_;
    if (at_ < skip_or_list_.size() && skip_or_list_[at_] == next_) continue;  // already recorded
    const std::int64_t i = next_;
    next_ += step_;
    return i;
  }
  return std::nullopt;
}

}  // namespace dasr
