#include "cluster/mpi_campaign.h"

#include <mpi.h>
#include <oneapi/tbb/concurrent_queue.h>
#include <oneapi/tbb/global_control.h>
#include <oneapi/tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <deque>
#include <limits>
#include <list>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <thread>

#include "campaign/coordinator.h"
#include "campaign/trial_pipeline.h"
#include "cluster/mpi_messages.h"
#include "cluster/wire.h"
#include "common/builtin_files.h"
#include "common/input_error.h"

namespace dasr::cluster {
namespace {

// Message tags, one set per phase (rows, then retained series), so that a rank already asking for
// the next phase's work is not answered by the previous one.
int TagRequest(int phase) { return 10 * phase + 1; }  // worker -> 0: int, how many indices it wants
int TagWork(int phase) { return 10 * phase + 2; }     // 0 -> worker: int64 indices; none: the phase is over
int TagResult(int phase) { return 10 * phase + 3; }   // worker -> 0: a batch of encoded TrialOutputs

// Polling MPI costs CPU the trials need: after each round the polling thread sleeps, 100 us after
// a round that found something, doubling to 1 ms while nothing happens.
class Backoff {
 public:
  void Wait(bool busy) {
    wait_us_ = busy ? kBusyUs : std::min(wait_us_ * 2, 1000);
    std::this_thread::sleep_for(std::chrono::microseconds(wait_us_));
  }

 private:
  static constexpr int kBusyUs = 100;
  int wait_us_ = kBusyUs;
};

bool Probe(int source, int tag, MPI_Status* status) {
  int flag = 0;
  MPI_Iprobe(source, tag, MPI_COMM_WORLD, &flag, status);
  return flag != 0;
}

// `trials` as rank 0 has them, on every rank.
std::vector<std::int64_t> BroadcastTrials(std::vector<std::int64_t> trials) {
  std::uint64_t size = trials.size();
  MPI_Bcast(&size, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD);
  trials.resize(size);
  MPI_Bcast(trials.data(), static_cast<int>(size), MPI_INT64_T, 0, MPI_COMM_WORLD);
  return trials;
}

// The trials of one phase, handed out in index order to whoever asks first (rank 0's own threads
// or a worker rank), never past the early-stop point.
class Dispenser {
 public:
  Dispenser(TrialQueue queue, std::function<std::int64_t()> stop_at) : queue_(std::move(queue)), stop_at_(std::move(stop_at)) {}
  std::vector<std::int64_t> Take(std::size_t k) {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<std::int64_t> out;
    for (std::optional<std::int64_t> i; out.size() < k && (i = queue_.Next(stop_at_()));) out.push_back(*i);
    return out;
  }

 private:
  TrialQueue queue_;
  std::function<std::int64_t()> stop_at_;
  std::mutex mutex_;
};

// Rank 0's side of a phase: serve requests, take results, and compute on its own threads too.
// Returns how many trials each rank computed.
std::vector<std::int64_t> RootPhase(int phase, const MpiSession& mpi, tbb::task_arena& arena, int threads,
                                    const Campaign& campaign, TrialQueue indices, const SeriesWanted& series_wanted,
                                    std::function<std::int64_t()> stop_at,
                                    const std::function<void(const TrialOutput&)>& write) {
  std::vector<std::int64_t> counted(static_cast<std::size_t>(mpi.size()), 0);  // trials each rank computed
  Dispenser dispenser(std::move(indices), std::move(stop_at));
  BackgroundTrials local(arena, threads, campaign, series_wanted, [&]() -> std::optional<std::int64_t> {
    const std::vector<std::int64_t> one = dispenser.Take(1);
    return one.empty() ? std::nullopt : std::optional<std::int64_t>(one[0]);
  });
  struct Pending {
    std::vector<std::int64_t> work;
    MPI_Request request;
  };
  std::list<Pending> pending;  // work messages on their way (a list: buffers stay put)
  int open_workers = mpi.size() - 1;
  std::int64_t outstanding = 0;  // handed to workers, not yet back
  bool local_done = false;
  Backoff backoff;
  while (!(local_done && open_workers == 0 && outstanding == 0)) {
    bool busy = false;
    MPI_Status status;
    if (Probe(MPI_ANY_SOURCE, TagRequest(phase), &status)) {
      int wanted = 0;
      MPI_Recv(&wanted, 1, MPI_INT, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      // Sent without waiting (a worker may itself be sending results), its buffer kept until done.
      Pending& p = pending.emplace_back();
      p.work = dispenser.Take(static_cast<std::size_t>(std::max(wanted, 1)));
      MPI_Isend(p.work.data(), static_cast<int>(p.work.size()), MPI_INT64_T, status.MPI_SOURCE, TagWork(phase), MPI_COMM_WORLD,
                &p.request);
      if (p.work.empty()) --open_workers;
      outstanding += static_cast<std::int64_t>(p.work.size());
      busy = true;
    }
    if (Probe(MPI_ANY_SOURCE, TagResult(phase), &status)) {
      for (const TrialOutput& out : DecodeBatch(ReceiveBytes(status))) {
        write(out);
        ++counted[static_cast<std::size_t>(status.MPI_SOURCE)];
        --outstanding;
      }
      busy = true;
    }
    TrialOutput out;
    for (BackgroundTrials::Poll p; !local_done && (p = local.TryPop(&out)) != BackgroundTrials::Poll::kNoneYet; busy = true) {
      if (p == BackgroundTrials::Poll::kAllTaken) {
        local_done = true;
      } else {
        write(out);
        ++counted[0];
      }
    }
    pending.remove_if([](Pending& p) {
      int done = 0;
      MPI_Test(&p.request, &done, MPI_STATUS_IGNORE);
      return done != 0;
    });
    backoff.Wait(busy);
  }
  for (Pending& p : pending) MPI_Wait(&p.request, MPI_STATUS_IGNORE);
  return counted;
}

// A worker rank's side: keep `threads + 1` trials queued or running, send each result back.
std::int64_t WorkerPhase(int phase, tbb::task_arena& arena, int threads, const Campaign& campaign, const SeriesWanted& series_wanted) {
  std::mutex mutex;
  std::condition_variable ready;
  std::deque<std::int64_t> queued;
  bool closed = false;
  BackgroundTrials results(arena, threads, campaign, series_wanted, [&]() -> std::optional<std::int64_t> {
    std::unique_lock<std::mutex> lock(mutex);
    ready.wait(lock, [&] { return !queued.empty() || closed; });
    if (queued.empty()) return std::nullopt;
    const std::int64_t i = queued.front();
    queued.pop_front();
    return i;
  });
  // Leaving early (an exception) must not leave the pipeline waiting for indices: close first.
  struct Close {
    std::mutex& mutex;
    std::condition_variable& ready;
    bool& closed;
    ~Close() {
      {
        std::lock_guard<std::mutex> lock(mutex);
        closed = true;
      }
      ready.notify_all();
    }
  } close{mutex, ready, closed};
  // Room for the trials running and enough queued to cover about 5 ms of asking: one more per
  // thread for slow trials, more for fast ones (measured as they finish).
  const auto start = std::chrono::steady_clock::now();
  std::int64_t received = 0, sent = 0;
  auto room = [&] {
    if (sent == 0) return std::int64_t{threads + 1};
    const double per_trial = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() * threads / sent;
    return threads + std::clamp<std::int64_t>(static_cast<std::int64_t>(std::ceil(0.005 * threads / per_trial)), 1, 256);
  };
  bool asking = false, is_closed = false, finished = false;
  Backoff backoff;
  while (!finished) {
    bool busy = false;
    if (const std::int64_t wanted = room() - (received - sent); !is_closed && !asking && wanted > 0) {
      const int count = static_cast<int>(wanted);
      MPI_Send(&count, 1, MPI_INT, 0, TagRequest(phase), MPI_COMM_WORLD);
      asking = true;
    }
    MPI_Status status;
    if (asking && Probe(0, TagWork(phase), &status)) {
      int count = 0;
      MPI_Get_count(&status, MPI_INT64_T, &count);
      std::vector<std::int64_t> work(static_cast<std::size_t>(count));
      MPI_Recv(work.data(), count, MPI_INT64_T, 0, TagWork(phase), MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      {
        std::lock_guard<std::mutex> lock(mutex);
        if (work.empty()) closed = is_closed = true;
        queued.insert(queued.end(), work.begin(), work.end());
      }
      ready.notify_all();
      received += count;
      asking = false;
      busy = true;
    }
    std::vector<TrialOutput> batch;  // every result ready now, in one message
    TrialOutput out;
    for (BackgroundTrials::Poll p; !finished && (p = results.TryPop(&out)) != BackgroundTrials::Poll::kNoneYet; busy = true) {
      if (p == BackgroundTrials::Poll::kAllTaken) finished = true;
      else batch.push_back(std::move(out));
    }
    if (!batch.empty()) {
      const std::string bytes = EncodeBatch(batch);
      MPI_Send(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, 0, TagResult(phase), MPI_COMM_WORLD);
      sent += static_cast<std::int64_t>(batch.size());
    }
    backoff.Wait(busy);
  }
  return sent;
}

}  // namespace

bool LaunchedByMpi() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"}) {
    if (std::getenv(name) != nullptr) return true;
  }
  return false;
}

MpiSession::MpiSession(int* argc, char*** argv) {
  int provided = 0;
  MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);
  if (provided < MPI_THREAD_FUNNELED) {
    std::fprintf(stderr, "dasr: failed: this MPI library does not allow threads beside the MPI thread\n");
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  MPI_Comm local;
  MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, rank_, MPI_INFO_NULL, &local);
  MPI_Comm_size(local, &local_size_);
  MPI_Comm_free(&local);
}

MpiSession::~MpiSession() { MPI_Finalize(); }

void MpiSession::Abort(int code) const {
  MPI_Abort(MPI_COMM_WORLD, code);
  std::exit(code);
}

Campaign LoadCampaignEverywhere(const std::string& path_or_name, const MpiSession& mpi) {
  std::string error, texts;
  Campaign campaign;
  if (mpi.rank() == 0) {
    error = Attempt([&] {
      campaign = LoadCampaign(path_or_name);
      texts = EncodeTexts(SourcesRead());
    });
  }
  RethrowEverywhere(Broadcast(error));
  texts = Broadcast(texts);
  if (mpi.rank() != 0) {
    ProvideSources(DecodeTexts(texts));
    campaign = LoadCampaign(path_or_name);
  }
  return campaign;
}

int DecideOnRoot(const std::function<int()>& decide, const MpiSession& mpi) {
  int value = 0;
  std::string error;
  if (mpi.rank() == 0) error = Attempt([&] { value = decide(); });
  RethrowEverywhere(Broadcast(error));
  MPI_Bcast(&value, 1, MPI_INT, 0, MPI_COMM_WORLD);
  return value;
}

CampaignSummary RunCampaignMpi(const Campaign& campaign, const CampaignRunOptions& options, const MpiSession& mpi) {
  const int threads = options.threads > 0 ? options.threads : std::max(1, ThreadCount(0) / mpi.local_size());
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
  tbb::task_arena arena(threads);

  // Rank 0 opens the ledger; every rank learns whether it could, so none waits for work that never comes.
  std::unique_ptr<CampaignCoordinator> coordinator;
  std::string error;
  if (mpi.rank() == 0) error = Attempt([&] { coordinator = std::make_unique<CampaignCoordinator>(campaign, options); });
  RethrowEverywhere(Broadcast(error));
  // Every rank records the series of the trials the coordinator names on their first run.
  const std::vector<std::int64_t> sampled = BroadcastTrials(mpi.rank() == 0 ? coordinator->SampledTrials() : std::vector<std::int64_t>{});
  const SeriesWanted first_run = [&](std::int64_t i) { return std::binary_search(sampled.begin(), sampled.end(), i); };
  const SeriesWanted rerun = [](std::int64_t) { return true; };

  try {
    if (mpi.rank() != 0) {
      CampaignSummary share;
      share.ran = WorkerPhase(1, arena, threads, campaign, first_run);
      WorkerPhase(2, arena, threads, campaign, rerun);
      return share;
    }
    const std::vector<std::int64_t> per_rank =
        RootPhase(1, mpi, arena, threads, campaign, coordinator->Todo(), first_run, [&] { return coordinator->StopAt(); },
                  [&](const TrialOutput& out) { coordinator->Record(out.row, out.series); });
    RootPhase(2, mpi, arena, threads, campaign, coordinator->EndRows(), rerun, [] { return std::numeric_limits<std::int64_t>::max(); },
              [&](const TrialOutput& out) { coordinator->RecordSeries(out.row.trial, out.series); });
    CampaignSummary summary = coordinator->Finish();
    summary.per_rank = per_rank;
    return summary;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dasr: failed on rank %d: %s\n", mpi.rank(), e.what());
    mpi.Abort(1);
  }
}

}  // namespace dasr::cluster
