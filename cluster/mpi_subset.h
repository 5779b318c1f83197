#pragma once

#include <functional>
#include <memory>
#include <string>

#include "campaign/run_subset.h"
#include "cluster/mpi_campaign.h"

namespace dasr::cluster {

/// `mpirun -n N dasr run` of a subset campaign ([estimator] method = "subset"), collective over
/// every rank. Every rank runs the same algorithm, which sees only margins, so every rank asks for
/// the same points. Each batch's points the ledger lacks are dealt round-robin (the k-th to rank
/// k mod N), each rank computes its share on its own oneTBB threads, and rank 0, the only process
/// that touches the ledger, commits its own rows as they finish and each worker's share as it
/// arrives, then broadcasts the batch's margins. The rows are a single-process run's, and a killed
/// job resumes as that run does. Returns the summary and estimate on rank 0, and the estimate and
/// this rank's share (run.ran) elsewhere. Throws InputError on every rank if the ledger cannot be
/// opened or the options ask for shards.
SubsetCampaignSummary RunSubsetCampaignMpi(const Campaign& campaign, const CampaignRunOptions& options, const MpiSession& mpi);

/// The rows of a collective run that asks for points in batches (subset simulation, a search).
struct MpiRows {
  std::unique_ptr<Ledger> ledger;  ///< rank 0's; null elsewhere
  StoredMargins stored;            ///< on every rank: what the ledger held at the start
  std::string where;               ///< the ledger's path, for errors
};
/// Rank 0 opens the ledger of options.out_dir for `campaign`, lets `check` refuse it (a throw), and
/// tells every rank what it holds; an error is an InputError on every rank.
MpiRows OpenRowsEverywhere(const Campaign& campaign, const CampaignRunOptions& options, const MpiSession& mpi,
                           const std::function<void(Ledger*)>& check);
/// A batch's points dealt round-robin over the ranks (the k-th to rank k mod N), each rank's share
/// computed on its own `threads` oneTBB threads (ComputeSubsetRow); rank 0, the only process that
/// touches `ledger`, commits its own rows as they finish and each worker's share as it arrives, then
/// broadcasts the batch's margins. Collective: every rank calls it with the same batch.
SubsetEvaluator MpiEvaluator(const Campaign& campaign, Ledger* ledger, int threads, const MpiSession& mpi, std::int64_t* ran);
/// Threads per rank: options.threads, or the node's cores shared among its ranks.
int MpiThreads(const CampaignRunOptions& options, const MpiSession& mpi);
/// Each rank's `ran`, on rank 0 (collective).
std::vector<std::int64_t> GatherRan(std::int64_t ran, const MpiSession& mpi);

}  // namespace dasr::cluster
