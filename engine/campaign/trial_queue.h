#pragma once

#include <cstdint>
#include <optional>
#include <vector>

namespace dasr {

/// The trial indices of one phase of a campaign run, in increasing order, streamed: memory in the
/// number of trials already done (or listed), never in the campaign's trial count, so a campaign
/// of 2^32 trials needs no to-do list. Not thread-safe: one caller at a time.
class TrialQueue {
 public:
  /// Shard `k` of `n` of [0, end) (indices i with i % n == k), skipping `done` (sorted, increasing).
  static TrialQueue Shard(std::int64_t end, int k, int n, std::vector<std::int64_t> done);
  /// Exactly `indices` (sorted, increasing).
  static TrialQueue List(std::vector<std::int64_t> indices);

  /// The next index, or nullopt when the queue is empty or the next index is >= stop_at.
  std::optional<std::int64_t> Next(std::int64_t stop_at);

 private:
  TrialQueue() = default;
  bool listed_ = false;
  std::vector<std::int64_t> skip_or_list_;  ///< the done trials (Shard) or the indices (List)
  std::size_t at_ = 0;                      ///< cursor into skip_or_list_
  std::int64_t next_ = 0, end_ = 0, step_ = 1;
};

}  // namespace dasr
