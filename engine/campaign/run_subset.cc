#include "campaign/run_subset.h"

#include <oneapi/tbb/global_control.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_arena.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fmt/format.h>
#include <map>
#include <mutex>
#include <optional>

#include "campaign/input_space.h"
#include "campaign/sampling_design.h"
#include "common/input_error.h"

namespace dasr {
namespace {

// The options the campaign's algorithm runs with: its first level is the design's points.
SubsetOptions OptionsOf(const Campaign& campaign) {
  SubsetOptions o = campaign.estimator.subset;
  o.first_level_point = [&campaign](std::int64_t index, Eigen::VectorXd* u) { campaign.design->Point(index, u); };
  return o;
}

// The stored margins of the estimated requirement, by trial, with each row's u as stored.
struct Stored {
  std::map<std::int64_t, std::pair<double, std::string>> by_trial;
  // The margin of `point` if its row is stored; InputError if the row holds another point.
  std::optional<double> Find(const SubsetPoint& point, const std::string& where) const {
    const auto it = by_trial.find(point.index);
    if (it == by_trial.end()) return std::nullopt;
    if (it->second.second != UJson(point.u)) {
      throw InputError(fmt::format("{}: trial {} holds another point u than subset simulation asks for there: a ledger "
                                   "of another dasr version; rerun with --fresh",
                                   where, point.index));
    }
    return it->second.first;
  }
};

Stored ReadStored(const Campaign& campaign, const Ledger& ledger) {
  Stored s;
  for (const Ledger::Row& row : ledger.Rows()) {
    s.by_trial[row.trial] = {Ledger::MarginsOf(campaign, row)[static_cast<std::size_t>(campaign.estimator.requirement)], row.u};
  }
  return s;
}

void DemandSubset(const Campaign& campaign) {
  if (campaign.estimator.method != Estimator::Method::kSubset) {
    throw std::invalid_argument(campaign.name + ": not a subset campaign ([estimator] method = \"subset\")");
  }
}

}  // namespace

SubsetCampaignSummary RunSubsetCampaign(const Campaign& campaign, const CampaignRunOptions& options) {
  DemandSubset(campaign);
  if (options.shard_count > 1) {
    throw InputError(campaign.source + ": a subset campaign's levels depend on each other and cannot be sharded: run it whole");
  }
  const auto start = std::chrono::steady_clock::now();
  Ledger ledger(options.out_dir, campaign, options.fresh);
  const Stored stored = ReadStored(campaign, ledger);
  const int threads = ThreadCount(options.threads);
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
  tbb::task_arena arena(threads);
  const std::size_t requirement = static_cast<std::size_t>(campaign.estimator.requirement);
  std::mutex writing;
  SubsetCampaignSummary out;
  int shown_level = -1;
  const SubsetEvaluator evaluate = [&](const std::vector<SubsetPoint>& batch) {
    if (options.progress && batch.front().level != shown_level) {
      shown_level = batch.front().level;
      std::printf("subset level %d: from trial %lld\n", shown_level, static_cast<long long>(batch.front().index));
      std::fflush(stdout);
    }
    std::vector<double> g(batch.size());
    std::vector<std::size_t> missing;
    for (std::size_t i = 0; i < batch.size(); ++i) {
      const std::optional<double> known = stored.Find(batch[i], ledger.path());
      if (known) g[i] = *known; else missing.push_back(i);
    }
    arena.execute([&] {
      tbb::parallel_for(std::size_t{0}, missing.size(), [&](std::size_t k) {
        const SubsetPoint& point = batch[missing[k]];
        TrialRecord record = EvaluateTrial(campaign, point.u, /*record_series=*/false);
        record.index = point.index;
        g[missing[k]] = record.margins[requirement];
        const Ledger::Row row = Ledger::RowOf(record);
        const std::lock_guard<std::mutex> lock(writing);
        ledger.InsertSubsetRow(row, point);
        ++out.run.ran;
      });
    });
    return g;
  };
  out.estimate = RunSubsetSimulation(campaign.inputs.dimension(), OptionsOf(campaign), evaluate);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ledger.RecordRunTime(seconds);
  CampaignSummary& r = out.run;
  r.trials = out.estimate.evaluations;
  r.recorded = static_cast<std::int64_t>(ledger.DoneTrials().size());
  const std::map<std::string, std::int64_t> counts = ledger.OutcomeCounts();
  const auto count = [&](TrialOutcome o) { const auto it = counts.find(ToString(o)); return it == counts.end() ? 0 : it->second; };
  r.passed = count(TrialOutcome::kPass);
  r.violated = count(TrialOutcome::kRequirementViolated);
  r.failed = count(TrialOutcome::kNumericalFailure);
  r.timed_out = count(TrialOutcome::kTimedOut);
  r.seconds = seconds;
  r.database = ledger.path();
  return out;
}

SubsetSummary StoredSubsetEstimate(const Campaign& campaign, const Ledger& ledger) {
  DemandSubset(campaign);
  const Stored stored = ReadStored(campaign, ledger);
  return RunSubsetSimulation(campaign.inputs.dimension(), OptionsOf(campaign), [&](const std::vector<SubsetPoint>& batch) {
    std::vector<double> g;
    for (const SubsetPoint& point : batch) {
      const std::optional<double> known = stored.Find(point, ledger.path());
      if (!known) break;
      g.push_back(*known);
    }
    return g;
  });
}

std::string SubsetReport(const Campaign& campaign, const SubsetSummary& e, const std::string& dir) {
  const Requirement& req = campaign.requirements[static_cast<std::size_t>(campaign.estimator.requirement)];
  const SubsetOptions& o = campaign.estimator.subset;
  std::string text = fmt::format("subset simulation of P[not ({})]: N = {} per level, p0 = {}, {} sampler; status {}\n", req.text,
                                 o.samples_per_level, o.p0,
                                 o.sampler == SubsetOptions::Sampler::kAdaptiveConditional ? "adaptive conditional" : "modified Metropolis",
                                 e.status);
  if (e.status == "incomplete") {
    return text + fmt::format("  {} trials recorded so far: run the campaign again to finish it\n", e.evaluations);
  }
  text += fmt::format("  p = {:.4g}, coefficient of variation {:.3f}, {:.0f}% interval [{:.4g}, {:.4g}]\n", e.probability, e.cov,
                      100 * o.confidence, e.lower, e.upper);
  text += fmt::format("  {} trials; plain Monte Carlo would need {:.4g} for the same coefficient of variation\n", e.evaluations,
                      e.monte_carlo_equivalent);
  text += "  level  threshold (margin)  P(level | previous)  gamma   delta   acceptance  trials so far\n";
  for (std::size_t l = 0; l < e.levels.size(); ++l) {
    const SubsetLevel& L = e.levels[l];
    text += fmt::format("  {:5}  {:18.6g}  {:19.4g}  {:5.2f}  {:6.3f}  {:>10}  {:13}\n", l, L.threshold, L.probability, L.gamma, L.cov,
                        std::isnan(L.acceptance) ? std::string("-") : fmt::format("{:.2f}", L.acceptance), L.evaluations);
  }
  text += fmt::format("  {} failure samples in the last level", e.failures.size());
  for (std::size_t i = 0; i < e.failures.size() && i < 8; ++i) text += fmt::format("{}{}", i ? ", " : ": trials ", e.failures[i]);
  text += e.failures.size() > 8 ? ", ...\n" : "\n";
  if (e.most_probable_failure >= 0) {
    text += fmt::format("  most probable failure point sampled: trial {} (|u| = {:.3f}); dasr replay {} {}\n", e.most_probable_failure,
                        e.most_probable_failure_norm, dir, e.most_probable_failure);
  }
  return text;
}

}  // namespace dasr
