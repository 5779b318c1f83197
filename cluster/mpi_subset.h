#pragma once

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

}  // namespace dasr::cluster
