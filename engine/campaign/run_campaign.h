#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "campaign/campaign.h"
#include "campaign/stop_rule.h"

namespace dasr {

class Ledger;

struct CampaignRunOptions {
  int threads = 0;           ///< 0: every core
  std::string out_dir;       ///< where campaign.sqlite lives
  bool fresh = false;        ///< delete an existing ledger first
  bool progress = true;      ///< a live bar on a terminal, a line every few seconds otherwise
  int shard_index = 0;       ///< run only trials with index % shard_count == shard_index
  int shard_count = 1;
  /// Makes the early-stop rule of a campaign with `[early_stop]` (analysis::MakeEarlyStopRule is
  /// dasr's); needed only then: such a campaign run whole without one is a std::invalid_argument.
  StopRuleFactory stop_rule;
};

struct CampaignSummary {
  std::int64_t trials = 0;        ///< in the campaign
  std::int64_t recorded = 0;      ///< rows in the ledger at the end
  std::int64_t ran = 0;           ///< trials this call ran
  std::int64_t passed = 0, violated = 0, failed = 0, timed_out = 0;  ///< over all recorded rows
  std::int64_t series_kept = 0;
  /// Trials this call computed a second time, after the rows, to record a series retention keeps:
  /// failures and the worst. The random sample records its series on the trial's first run.
  std::int64_t series_rerun = 0;
  double seconds = 0.0;
  std::string database;
  std::string stop_reason;  ///< why the campaign stopped early, if it did
  std::vector<std::int64_t> per_rank;  ///< under MPI: the trials each rank computed this run
  std::string Brief() const;
};

/// Fills the summary's counts over every row of `ledger`: passed, violated, failed, timed_out and recorded.
void CountOutcomes(const Ledger& ledger, CampaignSummary* summary);

/// The trials the retention rule draws at random from the first `effective` (those that count:
/// all, or up to an early stop): a pure function of the campaign's seed, an unbiased sample.
std::vector<std::int64_t> RandomlyRetainedTrials(const Campaign& campaign, std::int64_t effective);

/// `requested` worker threads, or every core for 0.
int ThreadCount(int requested);

/// Runs every trial of `campaign` not yet in the ledger of `options.out_dir`, in parallel (oneTBB,
/// one task per trial, no locks on the trial path), committing each row as it finishes (with its
/// series, for a trial of the random sample whose draw is already certain); then reruns the other
/// trials whose time series the retention rule names, to keep them. Killed at any moment, it loses
/// at most the trials in flight; run again, it finishes with exactly the rows and series an
/// uninterrupted run writes.
/// Throws InputError for a ledger of another campaign (see Ledger).
CampaignSummary RunCampaign(const Campaign& campaign, const CampaignRunOptions& options);

}  // namespace dasr
