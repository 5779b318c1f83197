#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "campaign/ledger.h"
#include "campaign/run_campaign.h"
#include "campaign/trial_queue.h"
#include "campaign/stop_rule.h"

namespace dasr {

class Progress;

/// The bookkeeping of one campaign run, shared by the local runner and the MPI one: the ledger,
/// the trials still to run, the early-stop rule, the progress display, retention and totals.
/// Used from one thread (the writer); StopAt() may be read from any.
class CampaignCoordinator {
 public:
  /// Opens (or creates) the ledger of options.out_dir; throws InputError as Ledger does, and
  /// std::invalid_argument for an early-stopping campaign run whole without options.stop_rule.
  CampaignCoordinator(const Campaign& campaign, const CampaignRunOptions& options);
  ~CampaignCoordinator();

  /// The trials of this shard still to run, in index order, streamed (call once).
  TrialQueue Todo();
  /// Trials at or past this index are not part of the campaign (it stopped early); any thread.
  std::int64_t StopAt() const { return stop_at_.load(std::memory_order_relaxed); }
  /// The trials of this shard whose series retention keeps whatever the rows turn out to be, sorted:
  /// the random sample, once the number of trials it is drawn from is certain (no early stop, or one
  /// already decided); else none. Fixed at construction.
  const std::vector<std::int64_t>& SampledTrials() const { return sampled_; }
  /// Whether `trial` is one of SampledTrials(), to be run with its series recorded; any thread.
  bool SeriesOnFirstRun(std::int64_t trial) const;
  /// Commits one finished trial's row, durably (with `series`, in the same transaction, for a
  /// trial of SampledTrials()), and advances the stop rule and the progress display.
  void Record(const Ledger::Row& row, const std::string& series);
  /// After the last row: drops rows past an early stop and returns the trials of this shard whose
  /// series the retention rule keeps and the ledger lacks (failures, the worst, a seeded sample not
  /// recorded on its first run), to rerun with their series recorded.
  TrialQueue EndRows();
  /// Commits a rerun trial's series.
  void RecordSeries(std::int64_t trial, const std::string& csv);
  /// Totals over every recorded row; adds this run's time to the manifest.
  CampaignSummary Finish();

 private:
  /// Adds the time since the last note to the manifest's run_seconds once a second has passed (or
  /// always, when `final`), so that a killed run's time is counted too.
  void NoteRunTime(bool final);

  const Campaign& campaign_;
  CampaignRunOptions options_;
  std::chrono::steady_clock::time_point start_, noted_;
  Ledger ledger_;
  std::vector<std::int64_t> done_;  ///< trials of this shard recorded before this run, sorted
  std::vector<std::int64_t> sampled_;  ///< SampledTrials()
  std::int64_t in_shard_ = 0, recorded_now_ = 0, failures_ = 0;
  bool early_stop_ = false;
  std::string stop_reason_;
  std::atomic<std::int64_t> stop_at_{0};
  std::unique_ptr<StopRule> rule_;
  std::unique_ptr<Progress> progress_;
  CampaignSummary summary_;
};

}  // namespace dasr
