#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "campaign/campaign.h"
#include "campaign/ledger.h"
#include "campaign/run_campaign.h"
#include "campaign/run_subset.h"
#include "search/falsification.h"

namespace dasr {

/// The map from the search's unit box [0, 1]^d to the campaign's input space u: an input whose law
/// is bounded (uniform, truncated normal, choice: Dispersion::Support) has u_j = Phi^-1(z_j), z_j
/// clamped to [1e-16, 1 - 1e-16], so that the box spans its support to within 1e-16 of its width in
/// probability; any other has u_j = k (2 z_j - 1), k standard deviations either side of nominal.
/// The box's centre is u = 0, the nominal inputs.
class SearchBox {
 public:
  SearchBox(const InputSpace& inputs, double sigma_bound);
  Eigen::VectorXd U(const Eigen::VectorXd& z) const;
  /// One line per input: its block, parameter and the range the box spans, as-applied values.
  std::string Describe(const InputSpace& inputs) const;

 private:
  std::vector<bool> bounded_;
  double k_;
};

/// What `dasr falsify` runs: the campaign's [falsify] with the command line's overrides.
struct FalsifyRun {
  Falsify falsify;
  CampaignRunOptions run;  ///< threads, out_dir, fresh, progress (shards are refused)
};

struct FalsifySummary {
  SearchSummary search;
  CampaignSummary rows;
  /// The counterexample: the first evaluation that violates the requirement, else the lowest robustness.
  std::int64_t counterexample = -1;
  std::optional<Ledger::Row> counterexample_row;
};

/// The search's identity in the ledger's manifest (key "search"): requirement, method, seed,
/// population and k.
std::string SearchManifest(const Campaign& campaign, const Falsify& f);
/// Claims `ledger` for the search: InputError if it holds the rows of another search (use --fresh
/// or another folder), else records the search's identity in it.
void ClaimForSearch(Ledger* ledger, const Campaign& campaign, const Falsify& f);
/// The summary once the search has run: the rows' totals, the run time and the counterexample's row.
FalsifySummary FinishSearch(Ledger* ledger, SearchSummary search, std::int64_t ran, double seconds);

/// The search over `searched`'s input space (a SearchedCampaign) (RunFalsification) into the ledger of run.out_dir: every
/// evaluation a row (trial = its evaluation index; its generation and place in the ledger's
/// estimator_points as level and chain), each generation's points run in parallel on run.threads.
/// Killed at any moment, run again it reads the rows it has and asks for the same points, so it ends
/// with the rows and counterexample of an uninterrupted search, for any thread count. InputError for
/// a campaign without dispersions or requirements, for shards, and for a ledger of another search.
FalsifySummary RunFalsifyCampaign(const Campaign& searched, const FalsifyRun& run);

/// The search of `campaign` (with `f`) evaluated by `compute` on what `stored` holds: what the local
/// and the MPI runners share. With `progress`, a line per generation on stdout.
SearchSummary RunFalsifyWith(const Campaign& campaign, const Falsify& f, const StoredMargins& stored, const std::string& where,
                             bool progress, const SubsetEvaluator& compute);

/// `campaign` with the estimator's requirement set to the searched one: the margin the row
/// helpers (ComputeSubsetRow, ReadStoredMargins) read.
Campaign SearchedCampaign(const Campaign& campaign, const Falsify& f);

/// The search a ledger holds (its manifest's "search"), or std::nullopt for a campaign's ledger: its
/// requirement, method, seed, population and k, the budget its rows spent, and no stop at the
/// first violation (so that StoredSearch replays every generation the rows hold).
std::optional<Falsify> StoredSearch(const Campaign& campaign, const Ledger& ledger);
/// The search replayed from the ledger's rows alone (no trial runs): what the rows' search found.
FalsifySummary StoredSearchSummary(const Campaign& campaign, const Falsify& f, const Ledger& ledger);

/// The counterexample's as-applied inputs beside the nominal ones (u = 0), per parameter: its name,
/// the nominal value and the row's, each "x" or "[x, y, z]" to 6 significant digits.
std::vector<std::array<std::string, 3>> InputsBesideNominal(const Campaign& campaign, const Ledger::Row& row);

/// What the search found, for people: the requirement, status, evaluations, the counterexample's
/// robustness and inputs (as applied, beside the nominal values) and the replay command for `dir`.
std::string FalsifyReport(const Campaign& campaign, const Falsify& f, const FalsifySummary& s, const std::string& dir,
                          const std::string& program);

}  // namespace dasr
