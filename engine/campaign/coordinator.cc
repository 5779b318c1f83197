#include "campaign/coordinator.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <set>
#include <stdexcept>
#include <unistd.h>

#include "campaign/metrics.h"

namespace dasr {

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

namespace {

// Whether a row meets the requirement the early-stop rule watches.
bool RequirementMet(const Campaign& c, const Ledger::Row& row) {
  if (c.early_stop.requirement < 0) return false;
  const std::size_t k = static_cast<std::size_t>(c.early_stop.requirement);
  return c.requirements[k].Met(row.metrics, Ledger::MarginsOf(c, row)[k]);
}

// `options`, demanding a stop rule where one is needed (before any file is made).
const CampaignRunOptions& Checked(const Campaign& c, const CampaignRunOptions& options) {
  if (c.early_stop.enabled && options.shard_count == 1 && !options.stop_rule) {
    throw std::invalid_argument("campaign " + c.name + ": [early_stop] needs CampaignRunOptions::stop_rule");
  }
  return options;
}

}  // namespace

CampaignCoordinator::CampaignCoordinator(const Campaign& campaign, const CampaignRunOptions& options)
    : campaign_(campaign), options_(Checked(campaign, options)), start_(Clock::now()), noted_(start_), ledger_(options.out_dir, campaign, options.fresh) {
  // Early stop works on the whole campaign in one ledger (not on shards).
  early_stop_ = campaign.early_stop.enabled && options.shard_count == 1;
  const std::string stopped_at_text = ledger_.Manifest("stopped_at");
  stop_at_ = stopped_at_text.empty() ? campaign.trials : std::stoll(stopped_at_text);
  if (early_stop_) {
    rule_ = options.stop_rule(campaign);
    for (const Ledger::Row& row : ledger_.Rows()) rule_->Record(row.trial, row.outcome == "pass", RequirementMet(campaign, row));
    if (stopped_at_text.empty()) {
      const std::int64_t n = rule_->Check(&stop_reason_);
      if (n >= 0) stop_at_ = n;
    }
  }
  // This shard's trials below the stop: k, k + n, ... (counted, not listed: O(1) in the trial count).
  const std::int64_t k = options.shard_index, n = options.shard_count, end = stop_at_.load();
  in_shard_ = end > k ? (end - 1 - k) / n + 1 : 0;
  for (const std::int64_t i : ledger_.DoneTrials()) {
    if (i % n == k && i < end) done_.push_back(i);
  }
  // The sample is drawn from the trials that count; while an early stop may still move their number
  // it is unknown (and known only once every trial it is drawn from is recorded: no first run left).
  if (!early_stop_ || !stop_reason_.empty() || !stopped_at_text.empty()) {
    for (const std::int64_t i : RandomlyRetainedTrials(campaign, end)) {
      if (i % n == k) sampled_.push_back(i);
    }
  }
  progress_ = std::make_unique<Progress>(options.progress, in_shard_, static_cast<std::int64_t>(done_.size()));
  summary_.trials = campaign.trials;
  summary_.database = ledger_.path();
}

CampaignCoordinator::~CampaignCoordinator() = default;

TrialQueue CampaignCoordinator::Todo() {
  return TrialQueue::Shard(campaign_.trials, options_.shard_index, options_.shard_count, done_);
}

bool CampaignCoordinator::SeriesOnFirstRun(std::int64_t trial) const {
  return std::binary_search(sampled_.begin(), sampled_.end(), trial);
}

void CampaignCoordinator::Record(const Ledger::Row& row, const std::string& series) {
  if (SeriesOnFirstRun(row.trial)) {
    ledger_.InOneTransaction([&] {  // a kill leaves both or neither
      ledger_.InsertRow(row);
      ledger_.InsertSeries(row.trial, series);
    });
  } else {
    ledger_.InsertRow(row);  // autocommit: one durable row per finished trial
  }
  ++recorded_now_;
  if (row.outcome != "pass") ++failures_;
  if (early_stop_ && stop_reason_.empty()) {
    rule_->Record(row.trial, row.outcome == "pass", RequirementMet(campaign_, row));
    const std::int64_t n = rule_->Check(&stop_reason_);
    if (n >= 0) stop_at_ = n;
  }
  progress_->Update(static_cast<std::int64_t>(done_.size()) + recorded_now_, failures_);
  NoteRunTime(/*final=*/false);
}

void CampaignCoordinator::NoteRunTime(bool final) {
  const Clock::time_point now = Clock::now();
  const double seconds = std::chrono::duration<double>(now - noted_).count();
  if (!final && seconds < 1.0) return;
  ledger_.RecordRunTime(seconds);
  noted_ = now;
}

TrialQueue CampaignCoordinator::EndRows() {
  summary_.ran = recorded_now_;
  if (!stop_reason_.empty()) {
    // Rows past the stopping point (computed in parallel before it was known) are not part of it.
    summary_.ran -= ledger_.DeleteFrom(stop_at_.load());
    ledger_.SetManifest("stopped_at", std::to_string(stop_at_.load()));
    ledger_.SetManifest("stop_reason", stop_reason_);
  }
  summary_.stop_reason = ledger_.Manifest("stop_reason");
  // Retention: failures, the worst k and a seeded random sample keep their series; a trial is a pure
  // function of its index, so those not yet kept (the sample mostly is, since its first run) are
  // rerun with recording on.
  std::set<std::int64_t> keep;
  if (campaign_.retention.failures) {
    for (std::int64_t i : ledger_.NonPassing()) keep.insert(i);
  }
  if (campaign_.retention.worst_count > 0) {
    for (std::int64_t i : ledger_.Worst(campaign_.retention.worst_metric, campaign_.retention.worst_count)) keep.insert(i);
  }
  for (std::int64_t i : RandomlyRetainedTrials(campaign_, stop_at_.load())) keep.insert(i);
  std::vector<std::int64_t> to_record;
  for (std::int64_t i : keep) {
    if (i % options_.shard_count == options_.shard_index && !ledger_.HasSeries(i)) to_record.push_back(i);
  }
  return TrialQueue::List(std::move(to_record));
}

void CampaignCoordinator::RecordSeries(std::int64_t trial, const std::string& csv) {
  ledger_.InsertSeries(trial, csv);
  ++summary_.series_rerun;
  NoteRunTime(/*final=*/false);
}

CampaignSummary CampaignCoordinator::Finish() {
  progress_->Update(in_shard_, failures_, /*final=*/true);
  CountOutcomes(ledger_, &summary_);
  summary_.series_kept = ledger_.SeriesCount();
  NoteRunTime(/*final=*/true);
  summary_.seconds = std::chrono::duration<double>(noted_ - start_).count();
  return summary_;
}

}  // namespace dasr
