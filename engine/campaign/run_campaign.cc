#include "campaign/run_campaign.h"

#include <oneapi/tbb/concurrent_queue.h>
#include <oneapi/tbb/global_control.h>
#include <oneapi/tbb/parallel_for_each.h>
#include <oneapi/tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <fmt/format.h>
#include <map>
#include <set>
#include <thread>
#include <unistd.h>

#include "analysis/statistics.h"
#include "campaign/ledger.h"
#include "campaign/metrics.h"
#include "scenario/series_csv.h"

namespace dasr {
namespace {

using Clock = std::chrono::steady_clock;

// Trials/s, ETA and a bar on a terminal (redrawn in place); a plain line every 5 s otherwise.
class Progress {
 public:
  Progress(bool enabled, std::int64_t total, std::int64_t already)
      : enabled_(enabled), total_(total), start_done_(already), tty_(isatty(fileno(stderr)) != 0), start_(Clock::now()),
        last_(start_) {}
  void Update(std::int64_t done, std::int64_t failures, bool final = false) {
    if (!enabled_) return;
    const auto now = Clock::now();
    const double since = std::chrono::duration<double>(now - last_).count();
    if (!final && since < (tty_ ? 0.2 : 5.0)) return;
    last_ = now;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double rate = elapsed > 0 ? static_cast<double>(done - start_done_) / elapsed : 0.0;
    const double eta = rate > 0 ? static_cast<double>(total_ - done) / rate : 0.0;
    const double fraction = total_ > 0 ? static_cast<double>(done) / static_cast<double>(total_) : 1.0;
    if (tty_) {
      const int width = 30, filled = static_cast<int>(fraction * width);
      std::fprintf(stderr, "\r[%s%s] %lld/%lld trials, %lld failures, %.1f trials/s, ETA %.0f s   ",
                   std::string(filled, '#').c_str(), std::string(width - filled, '.').c_str(),
                   static_cast<long long>(done), static_cast<long long>(total_), static_cast<long long>(failures), rate, eta);
      if (final) std::fputc('\n', stderr);
    } else {
      std::fprintf(stderr, "progress: %lld/%lld trials, %lld failures, %.1f trials/s, ETA %.0f s\n",
                   static_cast<long long>(done), static_cast<long long>(total_), static_cast<long long>(failures), rate, eta);
    }
    std::fflush(stderr);
  }

 private:
  bool enabled_;
  std::int64_t total_, start_done_;
  bool tty_;
  Clock::time_point start_, last_;
};

// The early-stop rule over the first n trials, n = check_every, 2 check_every, ...: only complete
// prefixes count, so the stopping point is the same for any thread count or order.
class StopRule {
 public:
  StopRule(const Campaign& c) : c_(c), pass_(c.trials, -1), met_(c.trials, -1), next_(c.early_stop.check_every) {}
  void Record(std::int64_t index, bool pass, bool met) {
    pass_[index] = pass;
    met_[index] = met;
  }
  /// The n at which to stop (and why), or -1.
  std::int64_t Check(std::string* reason) {
    while (next_ <= c_.trials) {
      for (; known_ < next_; ++known_) {  // extend the complete prefix and its running sums
        if (pass_[known_] < 0) return -1;
        passed_ += pass_[known_];
        met_count_ += met_[known_];
      }
      const std::int64_t n = next_, k = passed_, m = met_count_;
      next_ += c_.early_stop.check_every;
      const EarlyStop& e = c_.early_stop;
      const analysis::Proportion rate = analysis::ClopperPearson(k, n, e.confidence);
      if (e.pass_rate_width > 0 && rate.upper - rate.lower < e.pass_rate_width) {
        *reason = fmt::format("pass-rate interval [{:.4f}, {:.4f}] narrower than {} after {} trials", rate.lower, rate.upper,
                              e.pass_rate_width, n);
        return n;
      }
      if (e.requirement >= 0) {
        const std::string& text = c_.requirements[e.requirement].text;
        const double lower = analysis::LowerBound(m, n, e.confidence);
        const double upper = analysis::ClopperPearson(m, n, 2 * e.confidence - 1).upper;  // one-sided at confidence
        if (lower >= e.at_least) {
          *reason = fmt::format("proved after {} trials: '{}' met in at least {:.4f} of cases at {:.0f}% confidence", n, text,
                                lower, 100 * e.confidence);
          return n;
        }
        if (upper < e.at_least) {
          *reason = fmt::format("refuted after {} trials: '{}' met in at most {:.4f} of cases at {:.0f}% confidence", n, text,
                                upper, 100 * e.confidence);
          return n;
        }
      }
    }
    return -1;
  }

 private:
  const Campaign& c_;
  std::vector<signed char> pass_, met_;
  std::int64_t next_, known_ = 0;
  std::int64_t passed_ = 0, met_count_ = 0;  // over trials [0, known_)
};

bool RequirementMet(const Campaign& c, const ScenarioMetrics& m) {
  if (c.early_stop.requirement < 0) return false;
  const Requirement& r = c.requirements[c.early_stop.requirement];
  return r.Holds(FindMetric(r.metric)->get(m));
}

}  // namespace

std::vector<std::int64_t> RandomlyRetainedTrials(const Campaign& campaign, std::int64_t effective) {
  const CounterRng pick(campaign.seed, "retention.random");
  std::set<std::int64_t> drawn;
  for (int k = 0; k < campaign.retention.random_count && k < effective; ++k) {
    drawn.insert(static_cast<std::int64_t>(pick.Bits(static_cast<std::uint64_t>(k)) % static_cast<std::uint64_t>(effective)));
  }
  return {drawn.begin(), drawn.end()};
}

std::string CampaignSummary::Brief() const {
  return (stop_reason.empty() ? "" : "stopped early: " + stop_reason + "\n") + fmt::format("{} of {} trials recorded ({} this run, {:.1f} s): {} pass, {} requirement violated, {} numerical "
                     "failure, {} timed out; {} time series kept; {}",
                     recorded, trials, ran, seconds, passed, violated, failed, timed_out, series_kept, database);
}

CampaignSummary RunCampaign(const Campaign& campaign, const CampaignRunOptions& options) {
  const auto start = Clock::now();
  Ledger ledger(options.out_dir, campaign, options.fresh);
  const std::vector<std::int64_t> done_list = ledger.DoneTrials();
  const std::set<std::int64_t> done(done_list.begin(), done_list.end());
  // Early stop works on the whole campaign in one ledger (not on shards).
  const bool early_stop = campaign.early_stop.enabled && options.shard_count == 1;
  const std::string stopped_at_text = ledger.Manifest("stopped_at");
  const std::int64_t trials = stopped_at_text.empty() ? campaign.trials : std::stoll(stopped_at_text);
  StopRule rule(campaign);
  if (early_stop) {
    for (const Ledger::Row& row : ledger.Rows()) {
      bool met = false;
      if (campaign.early_stop.requirement >= 0) {
        const Requirement& r = campaign.requirements[campaign.early_stop.requirement];
        met = r.Holds(row.metrics[MetricIndex(r.metric)]);
      }
      rule.Record(row.trial, row.outcome == "pass", met);
    }
  }
  std::atomic<std::int64_t> stop_at{trials};
  std::string stop_reason;
  if (early_stop && stopped_at_text.empty()) {
    const std::int64_t n = rule.Check(&stop_reason);
    if (n >= 0) stop_at = n;
  }
  std::vector<std::int64_t> todo;
  std::int64_t in_shard = 0;
  for (std::int64_t i = 0; i < stop_at.load(); ++i) {
    if (i % options.shard_count != options.shard_index) continue;
    ++in_shard;
    if (done.count(i) == 0) todo.push_back(i);
  }

  const int threads = options.threads > 0 ? options.threads : static_cast<int>(std::thread::hardware_concurrency());
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(std::max(1, threads)));
  tbb::task_arena arena(std::max(1, threads));
  tbb::concurrent_bounded_queue<TrialRecord> finished;
  finished.set_capacity(1024);  // memory stays flat however many trials there are
  std::atomic<bool> computing{true};
  CampaignSummary summary;
  summary.trials = campaign.trials;
  summary.database = ledger.path();

  // The writer: this thread commits rows as they arrive while the arena computes them.
  std::thread workers([&] {
    arena.execute([&] {
      tbb::parallel_for_each(todo.begin(), todo.end(), [&](std::int64_t index) {
        if (index >= stop_at.load(std::memory_order_relaxed)) return;  // stopped early
        finished.push(RunTrial(campaign, index, /*record_series=*/false));
      });
    });
    computing = false;
    TrialRecord stop;
    stop.index = -1;
    finished.push(stop);  // wakes the writer
  });
  Progress progress(options.progress, in_shard, in_shard - static_cast<std::int64_t>(todo.size()));
  std::int64_t failures = 0, recorded_now = 0;
  for (;;) {
    TrialRecord record;
    finished.pop(record);
    if (record.index < 0) {
      if (!computing && finished.empty()) break;
      continue;
    }
    ledger.Insert(record);  // autocommit: one durable row per finished trial
    ++recorded_now;
    if (record.outcome != TrialOutcome::kPass) ++failures;
    if (early_stop && stop_reason.empty()) {
      rule.Record(record.index, record.outcome == TrialOutcome::kPass, RequirementMet(campaign, record.metrics));
      const std::int64_t n = rule.Check(&stop_reason);
      if (n >= 0) stop_at = n;
    }
    progress.Update(in_shard - static_cast<std::int64_t>(todo.size()) + recorded_now, failures);
  }
  workers.join();
  summary.ran = recorded_now;
  if (!stop_reason.empty()) {
    // Rows past the stopping point (computed in parallel before it was known) are not part of it.
    summary.ran -= ledger.DeleteFrom(stop_at.load());
    ledger.SetManifest("stopped_at", std::to_string(stop_at.load()));
    ledger.SetManifest("stop_reason", stop_reason);
  }
  summary.stop_reason = ledger.Manifest("stop_reason");

  // Retention: failures, the worst k and a seeded random sample keep their series; a trial is a pure
  // function of its index, so they are rerun with recording on (and already kept ones skipped).
  std::set<std::int64_t> keep;
  if (campaign.retention.failures) {
    for (std::int64_t i : ledger.NonPassing()) keep.insert(i);
  }
  if (campaign.retention.worst_count > 0) {
    for (std::int64_t i : ledger.Worst(campaign.retention.worst_metric, campaign.retention.worst_count)) keep.insert(i);
  }
  for (std::int64_t i : RandomlyRetainedTrials(campaign, stop_at.load())) keep.insert(i);
  std::vector<std::int64_t> to_record;
  for (std::int64_t i : keep) {
    if (i % options.shard_count == options.shard_index && !ledger.HasSeries(i)) to_record.push_back(i);
  }
  // In batches, so that memory holds a few series at a time however many trials are kept.
  const std::size_t batch = 4 * static_cast<std::size_t>(std::max(1, threads));
  for (std::size_t begin = 0; begin < to_record.size(); begin += batch) {
    const std::size_t end = std::min(to_record.size(), begin + batch);
    std::vector<std::string> csv(end - begin);
    arena.execute([&] {
      tbb::parallel_for(begin, end, [&](std::size_t k) {
        const TrialRecord r = RunTrial(campaign, to_record[k], /*record_series=*/true);
        std::vector<SeriesRow> kept;
        for (std::size_t i = 0; i < r.series.size(); ++i) {
          if ((i + 1) % static_cast<std::size_t>(campaign.retention.stride) == 0 || i + 1 == r.series.size()) {
            kept.push_back(r.series[i]);
          }
        }
        csv[k - begin] = SeriesCsvText(kept);
      });
    });
    for (std::size_t k = begin; k < end; ++k) ledger.InsertSeries(to_record[k], csv[k - begin]);
  }
  progress.Update(in_shard, failures, /*final=*/true);

  // Totals over every recorded row.
  std::map<std::string, std::int64_t> counts = ledger.OutcomeCounts();
  summary.passed = counts[ToString(TrialOutcome::kPass)];
  summary.violated = counts[ToString(TrialOutcome::kRequirementViolated)];
  summary.failed = counts[ToString(TrialOutcome::kNumericalFailure)];
  summary.timed_out = counts[ToString(TrialOutcome::kTimedOut)];
  summary.recorded = summary.passed + summary.violated + summary.failed + summary.timed_out;
  summary.series_kept = ledger.SeriesCount();
  summary.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  ledger.RecordRunTime(summary.seconds);
  return summary;
}

}  // namespace dasr
