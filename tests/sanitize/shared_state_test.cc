// dasr's own state shared between threads, touched from std::threads rather than oneTBB tasks, so
// that ThreadSanitizer (the tsan preset) checks it: tests/sanitize/tsan.supp hides every report
// whose stack runs through the uninstrumented libtbb, and these accesses' stacks do not. A real
// race here fails the tsan suite (halt_on_error=1); in the other builds they are plain tests.
#include <gtest/gtest.h>

#include <oneapi/tbb/task_arena.h>

#include <atomic>
#include <stdexcept>
#include <thread>
#include <vector>

#include "analysis/early_stop.h"
#include "campaign/campaign.h"
#include "campaign/coordinator.h"
#include "campaign/ledger.h"
#include "campaign/trial.h"
#include "campaign/trial_pipeline.h"
#include "support/program.h"

namespace dasr {
namespace {

TEST(SharedState, StopIndexIsReadByOtherThreadsWhileRecordMovesIt) {
  // early_stop.toml proves its requirement at n = 35 of 100 trials: Record() moves the stop index
  // from 100 to 35 while two threads read it, as the pipeline's index source and the MPI
  // dispatcher do.
  const Campaign c = LoadCampaign(testing::TestCampaign("early_stop"));
  CampaignRunOptions options;
  options.out_dir = testing::TempDir("shared_stop").string();
  options.progress = false;
  options.stop_rule = analysis::MakeEarlyStopRule;
  CampaignCoordinator coordinator(c, options);
  ASSERT_EQ(coordinator.StopAt(), c.trials);

  std::vector<std::int64_t> seen(2, -1);
  std::vector<std::thread> readers;
  for (std::size_t r = 0; r < seen.size(); ++r) {
    readers.emplace_back([&coordinator, &c, &seen, r] {
      std::int64_t s = c.trials;
      while (s == c.trials) {
        s = coordinator.StopAt();
        std::this_thread::yield();
      }
      seen[r] = s;
    });
  }
  for (std::int64_t i = 0; i < c.trials && i < coordinator.StopAt(); ++i) {
    const TrialOutput out = ComputeTrial(c, i, coordinator.SeriesOnFirstRun(i));
    coordinator.Record(out.row, out.series);
  }
  for (std::thread& t : readers) t.join();
  EXPECT_EQ(coordinator.StopAt(), 35);
  EXPECT_EQ(seen, std::vector<std::int64_t>(2, 35));
}

TEST(SharedState, AComputingErrorReachesTheOwnerAfterTheOutputsBeforeIt) {
  // The background thread stores the error, then pushes the end; the owner reads it after taking
  // the end. The index source fails at the fourth index.
  const Campaign c = LoadCampaign(testing::TestCampaign("small"));
  tbb::task_arena arena(2);
  std::int64_t next = 0;  // only the serial index source touches it
  BackgroundTrials trials(arena, 2, c, [](std::int64_t) { return false; }, [&next]() -> std::optional<std::int64_t> {
    if (next == 3) throw std::runtime_error("the index source failed");
    return next++;
  });
  int taken = 0;
  try {
    for (TrialOutput out; trials.Pop(&out);) {
      EXPECT_LT(out.row.trial, 3);
      ++taken;
    }
    ADD_FAILURE() << "the error was lost";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "the index source failed");
  }
  EXPECT_LE(taken, 3);
  TrialOutput out;
  EXPECT_FALSE(trials.Pop(&out)) << "outputs after the end";
}

TEST(SharedState, AnOwnerThatLeavesEarlyStopsTheBackgroundThread) {
  // The owner takes two outputs of an endless index source and leaves: the destructor tells the
  // thread to stop, drains what is still coming and joins it.
  const Campaign c = LoadCampaign(testing::TestCampaign("small"));
  tbb::task_arena arena(2);
  std::int64_t next = 0;
  std::atomic<std::int64_t> handed_out{0};
  {
    BackgroundTrials trials(arena, 2, c, [](std::int64_t) { return false; }, [&]() -> std::optional<std::int64_t> {
      handed_out = next + 1;
      return next++ % c.trials;
    });
    TrialOutput out;
    ASSERT_TRUE(trials.Pop(&out));
    ASSERT_TRUE(trials.Pop(&out));
  }
  EXPECT_GE(handed_out.load(), 2);
}

}  // namespace
}  // namespace dasr
