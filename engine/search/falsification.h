#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace dasr {

/// How a falsification searches: the optimiser (pagmo2's CMA-ES or differential evolution over the
/// unit box, or plain random sampling from the inputs' own law), the evaluations it may spend and
/// the generation size.
struct FalsifyOptions {
  enum class Method { kCmaes, kDe, kRandom };
  Method method = Method::kCmaes;
  std::int64_t budget = 1000;     ///< the most evaluations
  int population = 0;             ///< evaluations per generation; 0: PopulationFor(d)
  std::uint64_t seed = 1;         ///< the optimiser's seed (pagmo's is its low 32 bits) and the random points'
  bool stop_at_violation = true;  ///< stop after the generation where robustness first reaches <= 0
  double sigma0 = 0.3;            ///< CMA-ES: the initial step, in the unit box
  /// The default generation size for d dimensions: CMA-ES's 4 + floor(3 ln d), at least 8.
  static int PopulationFor(int dimension);
};
const char* ToString(FalsifyOptions::Method method);
/// The method ToString names ("cmaes", "de", "random"); std::invalid_argument for any other text.
FalsifyOptions::Method MethodNamed(const std::string& name);

/// One point the search asks for: its evaluation index (0, 1, ... in the order asked), its
/// generation and place in it, and the point in the unit box [0, 1]^d (random sampling: empty, the
/// caller draws evaluation `index` from the inputs' law).
struct SearchPoint {
  std::int64_t index = 0;
  int generation = 0, individual = 0;
  Eigen::VectorXd z;
};

/// The robustness of a batch of points, in the batch's order (-infinity for a trial that did not
/// finish). Called serially; it may evaluate the batch in parallel. Returning fewer values than
/// points stops the search there (a ledger-only evaluator that lacks a row).
using SearchEvaluator = std::function<std::vector<double>(const std::vector<SearchPoint>& batch)>;

/// One generation's robustness: lowest, median and highest, and the lowest so far.
struct GenerationStats {
  int generation = 0;
  std::int64_t first_index = 0, evaluations = 0;
  double lowest = 0.0, median = 0.0, highest = 0.0, best_so_far = 0.0;
};

struct SearchSummary {
  /// "violated" (robustness <= 0 found), "budget" (spent without one) or "incomplete" (the evaluator
  /// stopped short).
  std::string status = "incomplete";
  std::int64_t evaluations = 0;
  std::int64_t best_index = -1;  ///< the lowest robustness's first evaluation
  double best = std::numeric_limits<double>::infinity();
  std::int64_t first_violation = -1;  ///< the first evaluation with robustness <= 0, or -1
  std::vector<GenerationStats> generations;
};

/// Minimises a robustness over [0, 1]^d with `options.method`, one generation at a time, each
/// generation's points handed to `evaluate` as one batch (so that they run in parallel).
/// Generation 0 is the box's centre and uniform points (CounterRng(seed, "falsify.start", i)); then
/// pagmo2's cmaes (memory on, bounds forced) or de (rand/1/exp) evolve one generation per call.
/// pagmo evaluates a generation one point at a time, but the points of a generation do not depend
/// on each other's values: a copy of the optimiser (its state and random engine included) is run
/// first to learn them, the batch is evaluated, and the optimiser itself then reads the values back.
/// The same options give the same points whatever `evaluate` does in parallel. The last generation
/// is cut to the budget.
SearchSummary RunFalsification(int dimension, const FalsifyOptions& options, const SearchEvaluator& evaluate);

}  // namespace dasr
