#include "campaign/run_falsify.h"

#include <oneapi/tbb/global_control.h>

#include <algorithm>
#include <array>
#include <boost/math/distributions/normal.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fmt/format.h>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>

#include "campaign/input_space.h"
#include "campaign/parameters.h"
#include "campaign/sampling_design.h"
#include "common/input_error.h"

namespace dasr {
namespace {

constexpr double kTiny = 1e-16;  // the bounded inputs' z is clamped to [kTiny, 1 - kTiny]

}  // namespace

SearchBox::SearchBox(const InputSpace& inputs, double sigma_bound) : k_(sigma_bound) {
  for (const Input& in : inputs.inputs()) bounded_.insert(bounded_.end(), static_cast<std::size_t>(in.size), in.law.Support().has_value());
}

Eigen::VectorXd SearchBox::U(const Eigen::VectorXd& z) const {
  static const boost::math::normal standard;
  Eigen::VectorXd u(z.size());
  for (Eigen::Index j = 0; j < z.size(); ++j) {
    u[j] = bounded_[static_cast<std::size_t>(j)] ? boost::math::quantile(standard, std::clamp(z[j], kTiny, 1.0 - kTiny))
                                                 : k_ * (2.0 * z[j] - 1.0);
  }
  return u;
}

std::string SearchBox::Describe(const InputSpace& inputs) const {
  std::string out;
  for (const Input& in : inputs.inputs()) {
    const bool bounded = bounded_[static_cast<std::size_t>(in.offset)];
    out += fmt::format("  {:<10} {}: {}\n", in.Block(), in.parameter.name,
                       bounded ? "its whole support" : fmt::format("u within [-{0:g}, {0:g}] (k standard deviations)", k_));
  }
  return out;
}

Campaign SearchedCampaign(const Campaign& campaign, const Falsify& f) {
  if (campaign.requirements.empty()) throw InputError(campaign.source + ": falsification searches for a violated requirement: the campaign has none");
  if (f.requirement < 0) {
    throw InputError(campaign.source + ": the campaign has several requirements: name the one to falsify ([falsify] requirement or --requirement)");
  }
  if (campaign.inputs.dimension() == 0) throw InputError(campaign.source + ": falsification searches the input space: the campaign has no dispersions");
  Campaign c = campaign;
  c.estimator.requirement = f.requirement;
  return c;
}

std::string SearchManifest(const Campaign& campaign, const Falsify& f) {
  nlohmann::ordered_json j;
  j["requirement"] = campaign.requirements[static_cast<std::size_t>(f.requirement)].text;
  j["method"] = ToString(f.search.method);
  j["seed"] = f.search.seed;
  j["population"] = f.search.population > 0 ? f.search.population : FalsifyOptions::PopulationFor(campaign.inputs.dimension());
  j["sigma_bound"] = f.sigma_bound;
  return j.dump();
}

SearchSummary RunFalsifyWith(const Campaign& campaign, const Falsify& f, const StoredMargins& stored, const std::string& where,
                             bool progress, const SubsetEvaluator& compute) {
  const SearchBox box(campaign.inputs, f.sigma_bound);
  std::vector<InputBlock> blocks;
  for (const Input& in : campaign.inputs.inputs()) blocks.push_back({in.law.name, in.size});
  // Random sampling: evaluation i is point i of a random design of the inputs' own law, seeded by the search's seed.
  const SamplingDesign random(DesignKind::kRandom, f.search.seed, blocks, std::max<std::int64_t>(f.search.budget, 1));
  const SubsetEvaluator rows = StoredOrComputed(stored, where, nullptr, compute);
  double best = std::numeric_limits<double>::infinity();
  const SearchEvaluator evaluate = [&](const std::vector<SearchPoint>& batch) {
    std::vector<SubsetPoint> points;
    for (const SearchPoint& p : batch) {
      SubsetPoint q;
      q.index = p.index;
      q.level = p.generation;
      q.chain = p.individual;
      if (p.z.size() > 0) q.u = box.U(p.z);
      else random.Point(p.index, &q.u);
      points.push_back(std::move(q));
    }
    const std::vector<double> g = rows(points);
    // A line for every generation that lowers the best robustness, and every tenth.
    if (progress && !g.empty()) {
      const double lowest = *std::min_element(g.begin(), g.end());
      const bool lower = lowest < best;
      best = std::min(best, lowest);
      if (lower || batch.front().generation % 10 == 0) {
        std::printf("generation %d: trials %lld-%lld, lowest robustness %.6g, best so far %.6g\n", batch.front().generation,
                    static_cast<long long>(batch.front().index), static_cast<long long>(batch.front().index + g.size() - 1), lowest, best);
        std::fflush(stdout);
      }
    }
    return g;
  };
  return RunFalsification(campaign.inputs.dimension(), f.search, evaluate);
}

FalsifySummary RunFalsifyCampaign(const Campaign& searched, const FalsifyRun& run) {
  if (run.run.shard_count > 1) throw InputError(searched.source + ": a search's generations depend on each other and cannot be sharded: run it whole");
  const auto start = std::chrono::steady_clock::now();
  Ledger ledger(run.run.out_dir, searched, run.run.fresh);
  ClaimForSearch(&ledger, searched, run.falsify);
  const int threads = ThreadCount(run.run.threads);
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
  std::int64_t ran = 0;
  const SubsetEvaluator compute = LocalEvaluator(searched, &ledger, threads, &ran);
  const StoredMargins stored = ReadStoredMargins(searched, ledger);
  SearchSummary search = RunFalsifyWith(searched, run.falsify, stored, ledger.path(), run.run.progress, compute);
  return FinishSearch(&ledger, std::move(search), ran, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
}

namespace {

// The counterexample of a search summary (the first violation, else the lowest robustness) and its row.
void FindCounterexample(const Ledger& ledger, FalsifySummary* out) {
  out->counterexample = out->search.first_violation >= 0 ? out->search.first_violation : out->search.best_index;
  if (out->counterexample >= 0) out->counterexample_row = ledger.StoredRow(out->counterexample);
}

}  // namespace

void ClaimForSearch(Ledger* ledger, const Campaign& campaign, const Falsify& f) {
  const std::string identity = SearchManifest(campaign, f), held = ledger->Manifest("search");
  if (!held.empty() && held != identity) {
    throw InputError(fmt::format("{}: holds the rows of another search ({}), not of {}: use --fresh or another --out", ledger->path(), held,
                                 identity));
  }
  ledger->SetManifest("search", identity);
}

FalsifySummary FinishSearch(Ledger* ledger, SearchSummary search, std::int64_t ran, double seconds) {
  FalsifySummary out;
  out.search = std::move(search);
  ledger->RecordRunTime(seconds);
  out.rows.trials = out.search.evaluations;
  out.rows.ran = ran;
  CountOutcomes(*ledger, &out.rows);
  out.rows.seconds = seconds;
  out.rows.database = ledger->path();
  FindCounterexample(*ledger, &out);
  return out;
}

std::optional<Falsify> StoredSearch(const Campaign& campaign, const Ledger& ledger) {
  const std::string text = ledger.Manifest("search");
  if (text.empty()) return std::nullopt;
  const nlohmann::json j = nlohmann::json::parse(text);
  Falsify f;
  for (std::size_t k = 0; k < campaign.requirements.size(); ++k) {
    if (campaign.requirements[k].text == j.at("requirement").get<std::string>()) f.requirement = static_cast<int>(k);
  }
  if (f.requirement < 0) throw InputError(ledger.path() + ": its search's requirement is not one of its campaign's");
  const std::string method = j.at("method").get<std::string>();
  f.search.method = MethodNamed(method);
  f.search.seed = j.at("seed").get<std::uint64_t>();
  f.search.population = j.at("population").get<int>();
  f.sigma_bound = j.at("sigma_bound").get<double>();
  f.search.budget = std::max<std::int64_t>(1, static_cast<std::int64_t>(ledger.DoneTrials().size()));
  f.search.stop_at_violation = false;
  return f;
}

FalsifySummary StoredSearchSummary(const Campaign& campaign, const Falsify& f, const Ledger& ledger) {
  const Campaign searched = SearchedCampaign(campaign, f);
  const StoredMargins stored = ReadStoredMargins(searched, ledger);
  const SubsetEvaluator nothing = [](const std::vector<SubsetPoint>&) { return std::vector<double>(); };
  FalsifySummary out;
  out.search = RunFalsifyWith(searched, f, stored, ledger.path(), false, nothing);  // the budget is the rows: it spends them all
  out.rows.trials = out.search.evaluations;
  CountOutcomes(ledger, &out.rows);
  out.rows.database = ledger.path();
  FindCounterexample(ledger, &out);
  return out;
}

namespace {

// "x" or "[x, y, z]" of an as-applied value, 6 significant digits.
std::string Shown(const nlohmann::json& v) {
  if (!v.is_array()) return fmt::format("{:.6g}", v.get<double>());
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += fmt::format("{}{:.6g}", i ? ", " : "", v[i].get<double>());
  return s + "]";
}

}  // namespace

std::vector<std::array<std::string, 3>> InputsBesideNominal(const Campaign& campaign, const Ledger::Row& row) {
  TrialEdit edit(campaign.base);
  const nlohmann::json nominal = nlohmann::json::parse(InputsJson(campaign.inputs.Apply(Eigen::VectorXd::Zero(campaign.inputs.dimension()), &edit)));
  const nlohmann::json found = nlohmann::json::parse(row.inputs);  // outlives the loop over its items
  std::vector<std::array<std::string, 3>> out;
  for (const auto& [parameter, value] : found.items()) {
    out.push_back({parameter, nominal.contains(parameter) ? Shown(nominal[parameter]) : "-", Shown(value)});
  }
  return out;
}

std::string FalsifyReport(const Campaign& campaign, const Falsify& f, const FalsifySummary& s, const std::string& dir,
                          const std::string& program) {
  const Requirement& r = campaign.requirements[static_cast<std::size_t>(f.requirement)];
  const int population = f.search.population > 0 ? f.search.population : FalsifyOptions::PopulationFor(campaign.inputs.dimension());
  const std::string outcome = s.search.status == "violated" ? fmt::format("violated within {} evaluations", s.search.evaluations)
                              : s.search.status == "budget" ? fmt::format("not violated in {} evaluations (the budget)", s.search.evaluations)
                                                            : fmt::format("incomplete after {} evaluations", s.search.evaluations);
  std::string text = fmt::format("falsification of \"{}\" by {} (population {}, seed {}, k = {:g}, budget {}): {}\n", r.text,
                                 ToString(f.search.method), population, f.search.seed, f.sigma_bound, f.search.budget, outcome);
  if (s.counterexample < 0 || !s.counterexample_row) return text + "  no evaluation recorded yet: run it again to continue\n";
  const Ledger::Row& row = *s.counterexample_row;
  text += fmt::format("  lowest robustness {:.6g} (trial {}); {}\n", s.search.best, s.search.best_index,
                      s.search.first_violation >= 0 ? fmt::format("first violation: trial {}", s.search.first_violation)
                                                    : std::string("no violation found"));
  text += fmt::format("  {}: trial {}, robustness {:.6g}, outcome {}{}{}\n", s.search.first_violation >= 0 ? "counterexample" : "closest to violation",
                      s.counterexample, SubsetMargin(campaign, row), row.outcome, row.detail.empty() ? "" : ": ", row.detail);
  text += fmt::format("    {:<44} {:>28}  {:>28}\n", "input [SI units]", "at u = 0 (nominal)", "counterexample");
  for (const auto& [parameter, nominal, found] : InputsBesideNominal(campaign, row)) {
    text += fmt::format("    {:<44} {:>28}  {:>28}\n", parameter, nominal, found);
  }
  text += fmt::format("  replay: {} replay {} {}\n", program, dir, s.counterexample);
  return text;
}

}  // namespace dasr
