#include "cluster/mpi_falsify.h"

#include <oneapi/tbb/global_control.h>

#include <chrono>
#include <cstdio>

#include "cluster/mpi_subset.h"
#include "common/input_error.h"

namespace dasr::cluster {

FalsifySummary RunFalsifyCampaignMpi(const Campaign& searched, const FalsifyRun& run, const MpiSession& mpi) {
  const int threads = MpiThreads(run.run, mpi);
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
  const auto start = std::chrono::steady_clock::now();
  const bool root = mpi.rank() == 0;
  MpiRows rows = OpenRowsEverywhere(searched, run.run, mpi, [&](Ledger* ledger) {
    if (run.run.shard_count > 1) throw InputError(searched.source + ": a search's generations depend on each other and cannot be sharded");
    ClaimForSearch(ledger, searched, run.falsify);
  });
  SearchSummary search;
  std::int64_t ran = 0;
  try {
    const SubsetEvaluator compute = MpiEvaluator(searched, rows.ledger.get(), threads, mpi, &ran);
    search = RunFalsifyWith(searched, run.falsify, rows.stored, rows.where, run.run.progress && root, compute);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dasr: failed on rank %d: %s\n", mpi.rank(), e.what());
    mpi.Abort(1);
  }
  const std::vector<std::int64_t> per_rank = GatherRan(ran, mpi);
  if (!root) {
    FalsifySummary out;
    out.search = std::move(search);
    out.rows.ran = ran;
    return out;
  }
  std::int64_t total = 0;
  for (const std::int64_t n : per_rank) total += n;
  FalsifySummary out = FinishSearch(rows.ledger.get(), std::move(search), total,
                                    std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  out.rows.per_rank = per_rank;
  return out;
}

}  // namespace dasr::cluster
