#include "campaign/run_campaign.h"

#include <oneapi/tbb/global_control.h>
#include <oneapi/tbb/task_arena.h>

#include <algorithm>
#include <fmt/format.h>
#include <limits>
#include <map>
#include <set>
#include <thread>

#include "campaign/coordinator.h"
#include "campaign/trial_pipeline.h"
#include "scenario/series_csv.h"

namespace dasr {

TrialOutput ComputeTrial(const Campaign& campaign, std::int64_t index, bool record_series) {
  const TrialRecord r = RunTrial(campaign, index, record_series);
  TrialOutput out{Ledger::RowOf(r), {}};
  if (record_series) {
    std::vector<SeriesRow> kept;
    const std::size_t stride = static_cast<std::size_t>(campaign.retention.stride);
    for (std::size_t i = 0; i < r.series.size(); ++i) {
      if ((i + 1) % stride == 0 || i + 1 == r.series.size()) kept.push_back(r.series[i]);
    }
    out.series = SeriesCsvText(kept);
  }
  return out;
}

std::vector<std::int64_t> RandomlyRetainedTrials(const Campaign& campaign, std::int64_t effective) {
  const CounterRng pick(campaign.seed, "retention.random");
  std::set<std::int64_t> drawn;
  for (int k = 0; k < campaign.retention.random_count && k < effective; ++k) {
    drawn.insert(static_cast<std::int64_t>(pick.Bits(static_cast<std::uint64_t>(k)) % static_cast<std::uint64_t>(effective)));
  }
  return {drawn.begin(), drawn.end()};
}

std::string CampaignSummary::Brief() const {
  std::string ranks;
  for (std::size_t r = 0; r < per_rank.size(); ++r) ranks += fmt::format("{}{}", r ? ", " : "\ntrials computed per MPI rank: ", per_rank[r]);
  return (stop_reason.empty() ? "" : "stopped early: " + stop_reason + "\n") +
         fmt::format("{} of {} trials recorded ({} this run, {:.2f} s): {} pass, {} requirement violated, {} numerical "
                     "failure, {} timed out; {} time series kept ({} by a rerun); {}",
                     recorded, trials, ran, seconds, passed, violated, failed, timed_out, series_kept, series_rerun, database) +
         ranks;
}

void CountOutcomes(const Ledger& ledger, CampaignSummary* summary) {
  std::map<std::string, std::int64_t> counts = ledger.OutcomeCounts();
  summary->passed = counts[ToString(TrialOutcome::kPass)];
  summary->violated = counts[ToString(TrialOutcome::kRequirementViolated)];
  summary->failed = counts[ToString(TrialOutcome::kNumericalFailure)];
  summary->timed_out = counts[ToString(TrialOutcome::kTimedOut)];
  summary->recorded = summary->passed + summary->violated + summary->failed + summary->timed_out;
}

int ThreadCount(int requested) {
  return requested > 0 ? requested : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

BackgroundTrials::BackgroundTrials(tbb::task_arena& arena, int in_flight, const Campaign& campaign, SeriesWanted series_wanted,
                                   std::function<std::optional<std::int64_t>()> next)
    : series_wanted_(std::move(series_wanted)), next_(std::move(next)) {
  queue_.set_capacity(1024);
  thread_ = std::thread([this, &arena, in_flight, &campaign] {
    try {
      RunTrialPipeline(
          arena, in_flight, campaign, series_wanted_,
          [this]() -> std::optional<std::int64_t> { return stopping_ ? std::nullopt : next_(); },
          [this](TrialOutput&& out) { queue_.push(std::move(out)); });
    } catch (...) {
      error_ = std::current_exception();  // read by the owner after it takes the end
    }
    queue_.push(std::nullopt);  // the end
  });
}

BackgroundTrials::~BackgroundTrials() {
  stopping_ = true;
  for (std::optional<TrialOutput> discarded; !ended_;) {
    queue_.pop(discarded);
    ended_ = !discarded.has_value();
  }
  thread_.join();
}

bool BackgroundTrials::Take(std::optional<TrialOutput>&& item, TrialOutput* out) {
  ended_ = !item.has_value();
  if (ended_ && error_) std::rethrow_exception(error_);
  if (item) *out = std::move(*item);
  return !ended_;
}

bool BackgroundTrials::Pop(TrialOutput* out) {
  if (ended_) return false;
  std::optional<TrialOutput> item;
  queue_.pop(item);
  return Take(std::move(item), out);
}

BackgroundTrials::Poll BackgroundTrials::TryPop(TrialOutput* out) {
  if (ended_) return Poll::kAllTaken;
  std::optional<TrialOutput> item;
  if (!queue_.try_pop(item)) return Poll::kNoneYet;
  return Take(std::move(item), out) ? Poll::kGot : Poll::kAllTaken;
}

namespace {

// Computes the queue's trials (those before stop_at()) on the arena while this thread writes each output.
void ComputeAndWrite(tbb::task_arena& arena, int threads, const Campaign& campaign, TrialQueue queue, SeriesWanted series_wanted,
                     const std::function<std::int64_t()>& stop_at, const std::function<void(const TrialOutput&)>& write) {
  BackgroundTrials trials(arena, 2 * threads, campaign, std::move(series_wanted), [&] { return queue.Next(stop_at()); });
  for (TrialOutput out; trials.Pop(&out);) write(out);
}

}  // namespace

CampaignSummary RunCampaign(const Campaign& campaign, const CampaignRunOptions& options) {
  CampaignCoordinator coordinator(campaign, options);
  const int threads = ThreadCount(options.threads);
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
  tbb::task_arena arena(threads);
  auto stop_at = [&] { return coordinator.StopAt(); };
  ComputeAndWrite(arena, threads, campaign, coordinator.Todo(), [&](std::int64_t i) { return coordinator.SeriesOnFirstRun(i); },
                  stop_at, [&](const TrialOutput& out) { coordinator.Record(out.row, out.series); });
  ComputeAndWrite(arena, threads, campaign, coordinator.EndRows(), [](std::int64_t) { return true; },
                  [] { return std::numeric_limits<std::int64_t>::max(); },
                  [&](const TrialOutput& out) { coordinator.RecordSeries(out.row.trial, out.series); });
  return coordinator.Finish();
}

}  // namespace dasr
