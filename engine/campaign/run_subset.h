#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <utility>

#include "campaign/campaign.h"
#include "campaign/ledger.h"
#include "campaign/run_campaign.h"
#include "rare/subset_simulation.h"

namespace dasr {

/// A subset campaign's run: the rows' totals and the estimate.
struct SubsetCampaignSummary {
  CampaignSummary run;
  SubsetSummary estimate;
  std::optional<ImportanceSummary> importance;  ///< method = "importance": the estimate that follows
};

/// Runs the subset simulation of a campaign with `[estimator] method = "subset"` into the ledger of
/// options.out_dir: each batch of points the algorithm asks for (all of level 0, then one step of
/// every chain) is evaluated in parallel (oneTBB, EvaluateTrial), each row committed with its place
/// as it finishes; points already in the ledger are read, not run. Killed at any moment it loses at
/// most the trials in flight; run again it asks for the same points and ends with the rows of an
/// uninterrupted run, for any thread count (the algorithm sees only the margins, which depend only
/// on u). Throws InputError for a shard (the levels depend on each other) or a stored row whose u
/// is not the point the algorithm asks for (the ledger of another dasr version).
SubsetCampaignSummary RunSubsetCampaign(const Campaign& campaign, const CampaignRunOptions& options);

/// The margin of the estimated requirement in `row` as the ledger stores it (a non-finite metric as
/// NULL, read back as NaN), so that a row just computed and the same row read back give one margin.
double SubsetMargin(const Campaign& campaign, Ledger::Row row);

/// Runs the trial at `point` (EvaluateTrial, named by point.index): its row, and its margin (SubsetMargin)
/// in *margin. What the local and the MPI runners compute for each point the ledger lacks.
Ledger::Row ComputeSubsetRow(const Campaign& campaign, const SubsetPoint& point, double* margin);

/// What a ledger holds of a subset campaign: each stored row's margin (SubsetMargin) and u, by trial.
struct StoredMargins {
  std::map<std::int64_t, std::pair<double, std::string>> by_trial;
  /// The margin of `point` if its row is stored; InputError naming `where` if the row holds another
  /// point (the ledger of another dasr version).
  std::optional<double> Find(const SubsetPoint& point, const std::string& where) const;
};
StoredMargins ReadStoredMargins(const Campaign& campaign, const Ledger& ledger);

/// Called with each batch before it is looked up or computed (for progress lines).
using BatchAnnouncer = std::function<void(const std::vector<SubsetPoint>& batch)>;

/// The margins of a batch: read from `stored` where it holds the point (InputError naming `where`
/// for a row of another point), asked of `compute` for the others (in the batch's order); stopping
/// short where `compute` does. `announce` (if set) sees every batch first. `stored` and `compute`
/// must outlive the evaluator.
SubsetEvaluator StoredOrComputed(const StoredMargins& stored, const std::string& where, const BatchAnnouncer& announce,
                                 const SubsetEvaluator& compute);

/// Computes each point of a batch on `threads` oneTBB threads (ComputeSubsetRow) and commits its row
/// with its place to `ledger` as it finishes, counting them in *ran. `campaign`, `ledger` and `ran`
/// must outlive it.
SubsetEvaluator LocalEvaluator(const Campaign& campaign, Ledger* ledger, int threads, std::int64_t* ran);

/// The campaign's subset simulation on what is stored: `compute` gets each batch's points that
/// `stored` lacks (in the batch's order) and returns their margins (SubsetMargin of their rows),
/// committing the rows as it sees fit. With `progress`, a line per level on stdout. What the local
/// runner and the MPI one (cluster/mpi_subset.h) share.
SubsetSummary RunSubsetWith(const Campaign& campaign, const StoredMargins& stored, const std::string& where, bool progress,
                            const SubsetEvaluator& compute);

/// method = "importance": the mixture fitted to `subset`'s failure points (components), then
/// importance sampling on what is stored, as RunSubsetWith. std::nullopt for method = "subset", and
/// when the subset simulation has not finished or found no failure point.
std::optional<ImportanceSummary> RunImportanceWith(const Campaign& campaign, const StoredMargins& stored, const std::string& where,
                                                   bool progress, const SubsetSummary& subset, const SubsetEvaluator& compute);
/// The importance-sampling estimate from the ledger's rows alone (status "incomplete" where a row is missing).
std::optional<ImportanceSummary> StoredImportanceEstimate(const Campaign& campaign, const Ledger& ledger, const SubsetSummary& subset);

/// The totals of a subset run's ledger: rows by outcome, the trials the estimate took, and this run's.
CampaignSummary SubsetRunTotals(const Ledger& ledger, const SubsetSummary& estimate, std::int64_t ran, double seconds);

/// The estimate from the ledger's rows alone (status "incomplete" where a row is missing: the run
/// has not finished). Throws InputError as RunSubsetCampaign for a row of another point.
SubsetSummary StoredSubsetEstimate(const Campaign& campaign, const Ledger& ledger);

/// What the estimate says, in lines for people: the probability, its coefficient of variation and
/// interval, the trials and the plain-Monte-Carlo trials they replace, each level, the failure
/// samples and the most probable failure point, with the replay command for `dir`.
std::string SubsetReport(const Campaign& campaign, const SubsetSummary& estimate, const std::string& dir,
                         const std::optional<ImportanceSummary>& importance = std::nullopt);

}  // namespace dasr
