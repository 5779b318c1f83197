#include "campaign/run_subset.h"

#include <oneapi/tbb/global_control.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_arena.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fmt/format.h>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <optional>

#include "campaign/input_space.h"
#include "campaign/sampling_design.h"
#include "common/input_error.h"

namespace dasr {
namespace {

void DemandSubset(const Campaign& campaign) {
  if (!campaign.estimator.Rare()) {
    throw std::invalid_argument(campaign.name + ": not a subset campaign ([estimator] method = \"subset\" or \"importance\")");
  }
}

}  // namespace

double SubsetMargin(const Campaign& campaign, Ledger::Row row) {
  for (double& x : row.metrics) {
    if (!std::isfinite(x)) x = std::numeric_limits<double>::quiet_NaN();  // stored as NULL
  }
  return Ledger::MarginsOf(campaign, row)[static_cast<std::size_t>(campaign.estimator.requirement)];
}

Ledger::Row ComputeSubsetRow(const Campaign& campaign, const SubsetPoint& point, double* margin) {
  TrialRecord record = EvaluateTrial(campaign, point.u, /*record_series=*/false);
  record.index = point.index;
  Ledger::Row row = Ledger::RowOf(record);
  *margin = SubsetMargin(campaign, row);
  return row;
}

std::optional<double> StoredMargins::Find(const SubsetPoint& point, const std::string& where) const {
  const auto it = by_trial.find(point.index);
  if (it == by_trial.end()) return std::nullopt;
  if (it->second.second != UJson(point.u)) {
    throw InputError(fmt::format("{}: trial {} holds another point u than subset simulation asks for there: a ledger "
                                 "of another dasr version; rerun with --fresh",
                                 where, point.index));
  }
  return it->second.first;
}

StoredMargins ReadStoredMargins(const Campaign& campaign, const Ledger& ledger) {
  StoredMargins s;
  for (const Ledger::Row& row : ledger.Rows()) s.by_trial[row.trial] = {SubsetMargin(campaign, row), row.u};
  return s;
}

SubsetEvaluator StoredOrComputed(const StoredMargins& stored, const std::string& where, const BatchAnnouncer& announce,
                                 const SubsetEvaluator& compute) {
  return [&stored, where, announce, &compute](const std::vector<SubsetPoint>& batch) {
    if (announce) announce(batch);
    std::vector<double> g(batch.size());
    std::vector<std::size_t> missing;
    std::vector<SubsetPoint> points;
    for (std::size_t i = 0; i < batch.size(); ++i) {
      const std::optional<double> known = stored.Find(batch[i], where);
      if (known) {
        g[i] = *known;
      } else {
        missing.push_back(i);
        points.push_back(batch[i]);
      }
    }
    if (!points.empty()) {
      const std::vector<double> computed = compute(points);
      if (computed.size() < points.size()) g.resize(missing[computed.size()]);  // stopped short: the margins before the first lacking
      for (std::size_t k = 0; k < computed.size() && k < missing.size(); ++k) g[missing[k]] = computed[k];
    }
    return g;
  };
}

SubsetEvaluator LocalEvaluator(const Campaign& campaign, Ledger* ledger, int threads, std::int64_t* ran) {
  auto arena = std::make_shared<tbb::task_arena>(threads);
  auto writing = std::make_shared<std::mutex>();
  return [&campaign, ledger, ran, arena, writing](const std::vector<SubsetPoint>& points) {
    std::vector<double> g(points.size());
    arena->execute([&] {
      tbb::parallel_for(std::size_t{0}, points.size(), [&](std::size_t k) {
        const Ledger::Row row = ComputeSubsetRow(campaign, points[k], &g[k]);
        const std::lock_guard<std::mutex> lock(*writing);
        ledger->InsertSubsetRow(row, points[k]);
        ++*ran;
      });
    });
    return g;
  };
}

namespace {

// With `progress`, a line on stdout when a new level (or the importance samples) begins.
BatchAnnouncer LevelAnnouncer(bool progress) {
  if (!progress) return nullptr;
  auto shown = std::make_shared<int>(-2);  // the level last announced
  return [shown](const std::vector<SubsetPoint>& batch) {
    if (batch.front().level == *shown) return;
    *shown = batch.front().level;
    if (*shown >= 0) std::printf("subset level %d: from trial %lld\n", *shown, static_cast<long long>(batch.front().index));
    else std::printf("importance samples: from trial %lld\n", static_cast<long long>(batch.front().index));
    std::fflush(stdout);
  };
}

// An evaluator that computes nothing: a point the ledger lacks ends the run there ("incomplete").
std::vector<double> NothingComputed(const std::vector<SubsetPoint>&) { return {}; }

}  // namespace

SubsetSummary RunSubsetWith(const Campaign& campaign, const StoredMargins& stored, const std::string& where, bool progress,
                            const SubsetEvaluator& compute) {
  DemandSubset(campaign);
  SubsetOptions o = campaign.estimator.subset;
  o.first_level_point = [&campaign](std::int64_t index, Eigen::VectorXd* u) { campaign.design->Point(index, u); };
  return RunSubsetSimulation(campaign.inputs.dimension(), o, StoredOrComputed(stored, where, LevelAnnouncer(progress), compute));
}

std::optional<ImportanceSummary> RunImportanceWith(const Campaign& campaign, const StoredMargins& stored, const std::string& where,
                                                   bool progress, const SubsetSummary& subset, const SubsetEvaluator& compute) {
  if (campaign.estimator.method != Estimator::Method::kImportance || subset.status == "incomplete" || subset.failure_points.empty()) {
    return std::nullopt;
  }
  return RunImportanceSampling(campaign.inputs.dimension(), FitImportanceDensity(subset.failure_points, campaign.estimator.components),
                               campaign.estimator.importance, StoredOrComputed(stored, where, LevelAnnouncer(progress), compute));
}

std::optional<ImportanceSummary> StoredImportanceEstimate(const Campaign& campaign, const Ledger& ledger, const SubsetSummary& subset) {
  return RunImportanceWith(campaign, ReadStoredMargins(campaign, ledger), ledger.path(), false, subset, NothingComputed);
}

CampaignSummary SubsetRunTotals(const Ledger& ledger, const SubsetSummary& estimate, std::int64_t ran, double seconds) {
  CampaignSummary r;
  r.trials = estimate.evaluations;
  r.ran = ran;
  CountOutcomes(ledger, &r);
  r.seconds = seconds;
  r.database = ledger.path();
  return r;
}

SubsetCampaignSummary RunSubsetCampaign(const Campaign& campaign, const CampaignRunOptions& options) {
  DemandSubset(campaign);
  if (options.shard_count > 1) {
    throw InputError(campaign.source + ": a subset campaign's levels depend on each other and cannot be sharded: run it whole");
  }
  const auto start = std::chrono::steady_clock::now();
  Ledger ledger(options.out_dir, campaign, options.fresh);
  const int threads = ThreadCount(options.threads);
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
  std::int64_t ran = 0;
  SubsetCampaignSummary out;
  const SubsetEvaluator compute = LocalEvaluator(campaign, &ledger, threads, &ran);
  const StoredMargins stored = ReadStoredMargins(campaign, ledger);
  out.estimate = RunSubsetWith(campaign, stored, ledger.path(), options.progress, compute);
  out.importance = RunImportanceWith(campaign, stored, ledger.path(), options.progress, out.estimate, compute);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ledger.RecordRunTime(seconds);
  out.run = SubsetRunTotals(ledger, out.estimate, ran, seconds);
  return out;
}

SubsetSummary StoredSubsetEstimate(const Campaign& campaign, const Ledger& ledger) {
  return RunSubsetWith(campaign, ReadStoredMargins(campaign, ledger), ledger.path(), false, NothingComputed);
}

namespace {

std::string ImportanceReport(const Campaign& campaign, const ImportanceSummary& i) {
  const ImportanceOptions& o = campaign.estimator.importance;
  std::string text = fmt::format("importance sampling from {} mixture components fitted to those failure points ({} samples{}): status {}\n",
                                 i.density.centres.size() - (o.defensive > 0 ? 1 : 0), o.samples,
                                 o.defensive > 0 ? fmt::format(", defensive weight {}", o.defensive) : "", i.status);
  if (i.status != "done") return text;
  return text + fmt::format("  p = {:.4g}, coefficient of variation {:.3f}, {:.0f}% interval [{:.4g}, {:.4g}] (central limit); {} of {} "
                            "samples failed, effective sample size {:.0f}; plain Monte Carlo would need {:.4g}\n",
                            i.probability, i.cov, 100 * o.confidence, i.lower, i.upper, i.failures, i.evaluations,
                            i.effective_sample_size, i.monte_carlo_equivalent);
}

}  // namespace

std::string SubsetReport(const Campaign& campaign, const SubsetSummary& e, const std::string& dir,
                         const std::optional<ImportanceSummary>& importance) {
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
  if (importance) text += ImportanceReport(campaign, *importance);
  return text;
}

}  // namespace dasr
