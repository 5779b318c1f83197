// The streamed to-do list against a brute-force list, and a campaign of 2^32 trials that opens in
// O(1) memory (a list of its trials would need 32 GiB).
#include "campaign/trial_queue.h"

#include <gtest/gtest.h>
#include <malloc.h>

#include <set>

#include "analysis/early_stop.h"
#include "campaign/campaign.h"
#include "campaign/coordinator.h"
#include "common/builtin_files.h"
#include "support/program.h"

namespace dasr {
namespace {

std::vector<std::int64_t> Drain(TrialQueue q, std::int64_t stop_at) {
  std::vector<std::int64_t> out;
  for (std::optional<std::int64_t> i; (i = q.Next(stop_at));) out.push_back(*i);
  return out;
}

TEST(TrialQueue, IsTheShardMinusTheDoneTrialsInOrder) {
  const std::vector<std::int64_t> done = {0, 3, 4, 9, 10, 17, 29};
  for (const int n : {1, 2, 3, 7}) {
    for (int k = 0; k < n; ++k) {
      for (const std::int64_t stop_at : {0, 5, 30, 100}) {
        std::vector<std::int64_t> expected;
        for (std::int64_t i = 0; i < 30 && i < stop_at; ++i) {
          if (i % n == k && std::find(done.begin(), done.end(), i) == done.end()) expected.push_back(i);
        }
        std::vector<std::int64_t> shard_done;
        for (const std::int64_t i : done) {
          if (i % n == k) shard_done.push_back(i);
        }
        EXPECT_EQ(Drain(TrialQueue::Shard(30, k, n, shard_done), stop_at), expected) << k << "/" << n << " stop " << stop_at;
      }
    }
  }
  EXPECT_EQ(Drain(TrialQueue::List({2, 5, 8}), 6), (std::vector<std::int64_t>{2, 5}));
}

TEST(TrialQueue, ACampaignOfTwoToThe32TrialsOpensInConstantMemory) {
  std::string text = ReadSource(std::string(DASR_SOURCE_DIR) + "/bench/data/bookkeeping_10000.toml");
  text.replace(text.find("trials = 10000"), 14, "trials = 4294967296");
  text += "\n[early_stop]\npass_rate_interval_width = 0.01\n";
  const Campaign c = ParseCampaign(text, std::string(DASR_SOURCE_DIR) + "/bench/data/bookkeeping_10000.toml");
  CampaignRunOptions options;
  options.out_dir = testing::TempDir("two_to_the_32").string();
  options.progress = false;
  options.stop_rule = analysis::MakeEarlyStopRule;
  const std::size_t before = mallinfo2().uordblks;
  CampaignCoordinator coordinator(c, options);
  TrialQueue todo = coordinator.Todo();
  EXPECT_EQ(todo.Next(coordinator.StopAt()), 0);
  EXPECT_EQ(todo.Next(coordinator.StopAt()), 1);
  const std::size_t grown = mallinfo2().uordblks - before;
  EXPECT_LT(grown, 16u << 20) << "bytes allocated for the bookkeeping of 2^32 trials";
  std::printf("bookkeeping of 2^32 trials: %zu bytes\n", grown);
}

}  // namespace
}  // namespace dasr
