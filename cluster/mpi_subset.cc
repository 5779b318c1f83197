#include "cluster/mpi_subset.h"

#include <mpi.h>
#include <oneapi/tbb/global_control.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_arena.h>

#include <algorithm>
#include <bit>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <memory>
#include <mutex>
#include <stdexcept>

#include "cluster/mpi_messages.h"
#include "cluster/wire.h"

namespace dasr::cluster {
namespace {

constexpr int kTagRows = 101;  // worker -> 0: its share of a batch, encoded TrialOutputs

template <typename T>
void Put(std::string* bytes, T value) {
  char raw[sizeof(T)];
  std::memcpy(raw, &value, sizeof(T));
  bytes->append(raw, sizeof(T));
}

template <typename T>
T Take(const std::string& bytes, std::size_t* at) {
  if (*at + sizeof(T) > bytes.size()) throw std::runtime_error("a truncated message of stored margins");
  T value;
  std::memcpy(&value, bytes.data() + *at, sizeof(T));
  *at += sizeof(T);
  return value;
}

// The stored margins as bytes (doubles as their bit patterns), and back.
std::string EncodeStored(const StoredMargins& stored) {
  std::string bytes;
  for (const auto& [trial, entry] : stored.by_trial) {
    Put<std::int64_t>(&bytes, trial);
    Put<double>(&bytes, entry.first);
    Put<std::uint64_t>(&bytes, entry.second.size());
    bytes += entry.second;
  }
  return bytes;
}

StoredMargins DecodeStored(const std::string& bytes) {
  StoredMargins stored;
  for (std::size_t at = 0; at < bytes.size();) {
    const auto trial = Take<std::int64_t>(bytes, &at);
    const auto margin = Take<double>(bytes, &at);
    const auto size = Take<std::uint64_t>(bytes, &at);
    if (at + size > bytes.size()) throw std::runtime_error("a truncated message of stored margins");
    stored.by_trial[trial] = {margin, bytes.substr(at, size)};
    at += size;
  }
  return stored;
}

}  // namespace

MpiRows OpenRowsEverywhere(const Campaign& campaign, const CampaignRunOptions& options, const MpiSession& mpi,
                           const std::function<void(Ledger*)>& check) {
  MpiRows rows;
  const bool root = mpi.rank() == 0;
  const std::string error = root ? Attempt([&] {
    rows.ledger = std::make_unique<Ledger>(options.out_dir, campaign, options.fresh);
    if (check) check(rows.ledger.get());
    rows.stored = ReadStoredMargins(campaign, *rows.ledger);
  }) : "";
  RethrowEverywhere(Broadcast(error));
  rows.stored = DecodeStored(Broadcast(root ? EncodeStored(rows.stored) : ""));
  rows.where = root ? rows.ledger->path() : options.out_dir;
  return rows;
}

SubsetEvaluator MpiEvaluator(const Campaign& campaign, Ledger* ledger, int threads, const MpiSession& mpi, std::int64_t* ran) {
  auto arena = std::make_shared<tbb::task_arena>(threads);
  auto writing = std::make_shared<std::mutex>();
  return [&campaign, ledger, &mpi, ran, arena, writing](const std::vector<SubsetPoint>& points) {
    const bool root = mpi.rank() == 0;
    const std::size_t ranks = static_cast<std::size_t>(mpi.size()), rank = static_cast<std::size_t>(mpi.rank());
    std::vector<std::size_t> mine;
    for (std::size_t k = rank; k < points.size(); k += ranks) mine.push_back(k);
    std::vector<TrialOutput> rows(mine.size());
    std::vector<double> g(points.size());
    arena->execute([&] {
      tbb::parallel_for(std::size_t{0}, mine.size(), [&](std::size_t j) {
        const SubsetPoint& point = points[mine[j]];
        rows[j].row = ComputeSubsetRow(campaign, point, &g[mine[j]]);
        if (root) {
          const std::lock_guard<std::mutex> lock(*writing);
          ledger->InsertSubsetRow(rows[j].row, point);
        }
      });
    });
    *ran += static_cast<std::int64_t>(mine.size());
    if (!root) {
      const std::string bytes = EncodeBatch(rows);
      MPI_Send(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, 0, kTagRows, MPI_COMM_WORLD);
    } else {
      for (int r = 1; r < mpi.size(); ++r) {
        MPI_Status status;
        MPI_Probe(r, kTagRows, MPI_COMM_WORLD, &status);
        const std::vector<TrialOutput> share = DecodeBatch(ReceiveBytes(status));
        for (std::size_t j = 0; j < share.size(); ++j) {
          const std::size_t k = static_cast<std::size_t>(r) + j * ranks;  // the rank's j-th point
          if (k >= points.size() || share[j].row.trial != points[k].index) {
            throw std::runtime_error("rank " + std::to_string(r) + " sent rows of other points than it was dealt");
          }
          ledger->InsertSubsetRow(share[j].row, points[k]);
          g[k] = SubsetMargin(campaign, share[j].row);
        }
      }
    }
    MPI_Bcast(g.data(), static_cast<int>(g.size()), MPI_DOUBLE, 0, MPI_COMM_WORLD);
    return g;
  };
}

int MpiThreads(const CampaignRunOptions& options, const MpiSession& mpi) {
  return options.threads > 0 ? options.threads : std::max(1, ThreadCount(0) / mpi.local_size());
}

std::vector<std::int64_t> GatherRan(std::int64_t ran, const MpiSession& mpi) {
  std::vector<std::int64_t> per_rank(static_cast<std::size_t>(mpi.size()));
  MPI_Gather(&ran, 1, MPI_INT64_T, per_rank.data(), 1, MPI_INT64_T, 0, MPI_COMM_WORLD);
  return per_rank;
}

SubsetCampaignSummary RunSubsetCampaignMpi(const Campaign& campaign, const CampaignRunOptions& options, const MpiSession& mpi) {
  const int threads = MpiThreads(options, mpi);
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
  const auto start = std::chrono::steady_clock::now();
  const bool root = mpi.rank() == 0;
  // Rank 0 opens the ledger and tells every rank what it holds.
  MpiRows rows = OpenRowsEverywhere(campaign, options, mpi, [&](Ledger*) {
    if (options.shard_count > 1) {
      throw InputError(campaign.source + ": a subset campaign's levels depend on each other and cannot be sharded: run it whole");
    }
  });
  SubsetCampaignSummary out;
  std::int64_t ran = 0;
  try {
    const SubsetEvaluator compute = MpiEvaluator(campaign, rows.ledger.get(), threads, mpi, &ran);
    out.estimate = RunSubsetWith(campaign, rows.stored, rows.where, options.progress && root, compute);
    out.importance = RunImportanceWith(campaign, rows.stored, rows.where, options.progress && root, out.estimate, compute);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dasr: failed on rank %d: %s\n", mpi.rank(), e.what());
    mpi.Abort(1);
  }
  const std::vector<std::int64_t> per_rank = GatherRan(ran, mpi);
  if (!root) {
    out.run.ran = ran;
    return out;
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  rows.ledger->RecordRunTime(seconds);
  std::int64_t total = 0;
  for (const std::int64_t n : per_rank) total += n;
  out.run = SubsetRunTotals(*rows.ledger, out.estimate, total, seconds);
  out.run.per_rank = per_rank;
  return out;
}

}  // namespace dasr::cluster
