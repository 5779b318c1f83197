// Campaign throughput: trials per second of paper_singularity (a 67-trial shard, through the real
// ledger, without retention) on 1 and 2 threads. The 2-thread figure should be >= 1.9x the 1-thread one.
#include <benchmark/benchmark.h>

#include <filesystem>

#include "campaign/campaign.h"
#include "campaign/run_campaign.h"

namespace {

void BM_PaperSingularityTrials(benchmark::State& bench) {
  dasr::Campaign campaign = dasr::LoadCampaign("paper_singularity");
  campaign.retention = dasr::Retention{false, "", 0, 0};  // the trials alone, no series reruns
  dasr::CampaignRunOptions options;
  options.threads = static_cast<int>(bench.range(0));
  options.out_dir = (std::filesystem::temp_directory_path() / "dasr_campaign_bench").string();
  options.fresh = true;
  options.progress = false;
  options.shard_count = static_cast<int>(campaign.trials / 64);  // every 15th trial: 67 trials
  std::int64_t trials = 0;
  for (auto _ : bench) trials += dasr::RunCampaign(campaign, options).ran;
  bench.SetItemsProcessed(trials);
  std::filesystem::remove_all(options.out_dir);
}
BENCHMARK(BM_PaperSingularityTrials)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

}  // namespace
