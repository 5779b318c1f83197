#pragma once

#include "campaign/run_falsify.h"
#include "cluster/mpi_campaign.h"

namespace dasr::cluster {

/// `mpirun -n N dasr falsify` (collective over every rank): every rank runs the same search, which
/// sees only robustness values, so every rank asks for the same points; each generation's points the
/// ledger lacks are dealt over the ranks and their rows committed by rank 0 (MpiEvaluator). The rows
/// and the counterexample are a single-process search's, and a killed job resumes as that one does.
/// The summary on rank 0; elsewhere the search and this rank's share (rows.ran).
FalsifySummary RunFalsifyCampaignMpi(const Campaign& searched, const FalsifyRun& run, const MpiSession& mpi);

}  // namespace dasr::cluster
