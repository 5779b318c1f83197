#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "campaign/input_space.h"
#include "rare/importance_sampling.h"
#include "rare/subset_simulation.h"
#include "scenario/scenario.h"
#include "search/falsification.h"

namespace dasr {

namespace stl {
class Formula;
}
struct ScenarioMetrics;
class SamplingDesign;

/// "metric < value" (or <=, >, >=) over one of NumericMetrics(), or a requirement over time: a formula
/// of signal temporal logic over the trial's signals (stl/formula.h), its margin the formula's
/// robustness at time 0, computed online in the trial (stl/monitor.h).
struct Requirement {
  std::string metric;  ///< "" for a requirement over time
  std::string op;  ///< "<", "<=", ">", ">="
  double value = 0.0;
  std::string text;  ///< as written
  int column = -1;   ///< the metric's position in NumericMetrics() (and in ledger rows); -1 over time
  std::shared_ptr<const stl::Formula> formula;  ///< set for a requirement over time
  bool OverTime() const { return formula != nullptr; }
  /// Whether a metric value x meets it (a requirement on a metric only).
  bool Holds(double x) const;
  /// Whether a finished trial with numeric metrics `metrics` (NumericMetrics() order) and this
  /// requirement's margin `margin` meets it: the metric against the value, or, over time, margin > 0.
  bool Met(const std::vector<double>& metrics, double margin) const;
  /// The continuous margin g of the metric's value x: met iff g > 0 (at the threshold itself g = 0,
  /// which "<=" and ">=" count as met). For a threshold c > 0 in decades, so that every decade counts
  /// alike: log10(c / x) for "<", log10(x / c) for ">", x floored at the smallest normal double (a
  /// metric of exactly 0 is 308 decades inside "< c"); for c <= 0 in the metric's unit: c - x, x - c.
  /// NaN (the metric undefined) gives -infinity, the lowest margin, as a trial that did not finish.
  double Margin(double x) const;
};

/// Which trials keep their full time series: failures, the worst `worst_count` by `worst_metric`
/// (largest first), and `random_count` more drawn by the campaign's seed.
struct Retention {
  bool failures = true;
  std::string worst_metric;
  int worst_count = 0;
  int random_count = 0;
  int stride = 10;  ///< keep every stride-th sample (dasr replay writes them all)
};

/// Optional early stop, evaluated on the first n trials for n = check_every, 2 check_every, ... so
/// that where it stops does not depend on thread count or order: once the pass rate's confidence
/// sequence is narrower than `pass_rate_width`, or once `requirement` is proved or refuted at
/// `confidence`, by anytime-valid evidence (analysis/early_stop.h, analysis/sequential.h).
struct EarlyStop {
  bool enabled = false;
  double confidence = 0.9;
  double pass_rate_width = 0.0;  ///< 0: not used
  int requirement = -1;          ///< index into Campaign::requirements; -1: not used
  double at_least = 0.0;
  std::int64_t check_every = 50;
};

/// An acceptance criterion of `[verdict]` (or one of `[[verdict]]`): `requirement` met in at least
/// `at_least` of trials, or, with no requirement ("all"), the whole trial passing (outcome pass:
/// every requirement met). Proved when the one-sided Clopper-Pearson lower bound over the
/// campaign's trials at `confidence` reaches `at_least`, refuted when the upper bound is below it
/// (analysis/verdict.h). A trial that did not finish (numerical failure, timed out) meets none.
struct Criterion {
  std::string text;                        ///< the requirement as written, or "all"
  std::optional<Requirement> requirement;  ///< empty: the whole trial passes
  int index = -1;  ///< a requirement over time: its index in Campaign::requirements (its margin is stored)
  double at_least = 0.0;                   ///< a fraction, 0 < at_least < 1
  double confidence = 0.9;                 ///< 0 < confidence < 1
};

/// `[estimator]`: what a campaign's trials estimate and how their points are chosen. Monte Carlo
/// (the default) runs `trials` independent design points; subset simulation (rare/subset_simulation.h)
/// estimates P[requirement fails] level by level, each evaluated point a row (its level, chain, step
/// and parent in the ledger's table estimator_points), trial indices by the algorithm's layout.
/// Importance sampling (rare/importance_sampling.h) follows a subset simulation: its failure points
/// fit the mixture, and M more points (trials SubsetMaxEvaluations onwards, level -1 in
/// estimator_points) estimate p again.
struct Estimator {
  enum class Method { kMonteCarlo, kSubset, kImportance };
  Method method = Method::kMonteCarlo;
  int requirement = -1;  ///< index into Campaign::requirements whose margin the estimate is of
  SubsetOptions subset;  ///< its seed is the campaign's; level 0 takes the design's points 0..N-1
  ImportanceOptions importance;  ///< kImportance: samples, defensive; first_index and seed set at load
  int components = 1;            ///< kImportance: the mixture's components
  /// Whether trials are chosen by a rare-event method (subset simulation first), not a design.
  bool Rare() const { return method != Method::kMonteCarlo; }
};

/// `[falsify]`: the search `dasr falsify` runs by default (the command line overrides each key): the
/// lowest robustness (margin) of `requirement` over the input space, each input searched over its
/// support where its law is bounded (uniform, truncated normal, choice) and over `sigma_bound`
/// standard deviations either side of its nominal value where it is not (campaign/run_falsify.h).
struct Falsify {
  int requirement = -1;     ///< index into Campaign::requirements; -1 with none
  FalsifyOptions search;    ///< its seed defaults to the campaign's
  double sigma_bound = 3.0; ///< k: an unbounded input's u within [-k, k]
};

/// The most trials a campaign may ask for: 2^32, the Sobol' design's limit, and far beyond what any
/// machine runs. Checked at load, before anything is sized by the trial count.
inline constexpr std::int64_t kMaxTrials = std::int64_t{1} << 32;

/// A campaign file, loaded and bound: every dispersion's parameter exists in the base scenario, and
/// the dispersions form the input space; trial i runs the design's point i of it.
struct Campaign {
  std::string name;
  std::string description;
  std::string source;    ///< where it was read from
  std::string text;      ///< the campaign file as read
  std::string hash;      ///< of the campaign text, its base scenario's and its robot files' (hex FNV-1a 64)
  std::string scenario_source;
  Scenario base;
  std::int64_t trials = 0;
  std::uint64_t seed = 0;
  double max_trial_wall_time_s = 0.0;  ///< 0: no budget
  InputSpace inputs;                             ///< the dispersions, bound, as one vector u
  std::shared_ptr<const SamplingDesign> design;  ///< trial i's point u ([sampling] design; default random)
  std::vector<Requirement> requirements;
  Retention retention;
  EarlyStop early_stop;
  std::vector<Criterion> verdict;  ///< [verdict] / [[verdict]]: what `dasr run` exits 0 for; empty: none
  Estimator estimator;  ///< [estimator]; with subset simulation, trials = SubsetMaxEvaluations
  Falsify falsify;      ///< [falsify]: only `dasr falsify` reads it
};

/// Parses and binds a campaign file (format: README "Campaign files"); the base scenario path is
/// relative to `source`. Throws InputError naming the file, the key and the value.
Campaign ParseCampaign(const std::string& text, const std::string& source);
/// Loads a campaign by file path, or by the name of a shipped one (campaigns/<name>.toml).
Campaign LoadCampaign(const std::string& path_or_name);

/// The FNV-1a 64 hash of `text`, as 16 hex digits.
std::string HashText(const std::string& text);

}  // namespace dasr
