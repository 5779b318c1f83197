#pragma once

#include <functional>

#include "campaign/run_campaign.h"

namespace dasr::cluster {

/// Whether an MPI launcher (Open MPI's mpirun, Slurm's srun with PMIx) started this process.
bool LaunchedByMpi();

/// MPI for the life of the process: MPI_Init_thread (funneled: only the main thread of each rank
/// calls MPI) and MPI_Finalize.
class MpiSession {
 public:
  MpiSession(int* argc, char*** argv);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }
  /// Ranks on this machine (shared memory), to divide its cores among them.
  int local_size() const { return local_size_; }
  /// Ends every rank at once (a failure on one rank must not leave the others waiting).
  [[noreturn]] void Abort(int code) const;

 private:
  int rank_ = 0, size_ = 1, local_size_ = 1;
};

/// Loads a campaign on every rank from what rank 0 reads: rank 0 loads it from its disk (or the
/// built-in files) and sends the texts of every file it read, so the campaign, scenario and robot
/// files need exist only on rank 0's machine. Throws the same InputError on every rank.
Campaign LoadCampaignEverywhere(const std::string& path_or_name, const MpiSession& mpi);

/// Runs `decide` on rank 0 only and returns its value on every rank (so that every rank exits with
/// rank 0's code); what it throws on rank 0 is thrown on every rank, an InputError as one.
int DecideOnRoot(const std::function<int()>& decide, const MpiSession& mpi);

/// `mpirun -n N dasr run CAMPAIGN`: collective over every rank. Rank 0 owns the ledger (the only
/// process that touches the file system, so ranks on machines without a shared one work) and
/// hands out trial indices on request; every rank, rank 0 included, computes trials on its own
/// oneTBB threads (options.threads each; 0: this machine's cores divided among its ranks) and sends
/// each finished row back over MPI as it completes. A rank asks for more as soon as it has room,
/// so trials of unequal cost balance themselves. Rows are identical to a single-process run of
/// the same campaign; a killed job loses only the trials in flight and resumes when rerun.
/// Returns the campaign's summary on rank 0 and this rank's share (ran) elsewhere. Throws
/// InputError on every rank if the ledger cannot be opened.
CampaignSummary RunCampaignMpi(const Campaign& campaign, const CampaignRunOptions& options, const MpiSession& mpi);

}  // namespace dasr::cluster
