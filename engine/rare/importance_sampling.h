#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "rare/subset_simulation.h"

namespace dasr {

/// A Gaussian mixture importance density in standard normal space: component c is N(centre_c, I),
/// drawn with probability weight_c.
struct ImportanceDensity {
  std::vector<Eigen::VectorXd> centres;
  std::vector<double> weights;  ///< summing to 1
  /// log h(u) - log phi(u): the log of the density's ratio to the standard normal at u.
  double LogRatio(const Eigen::VectorXd& u) const;
};

/// The mixture fitted to failure points (standard normal, from subset simulation or a search):
/// `components` clusters by Lloyd's k-means (started from the point nearest the origin, then each
/// farthest from the centres so far; 100 iterations at most), each a unit-covariance component at
/// its cluster's mean, weighted by its share of the points. Unit covariance, not the clusters' own:
/// in many dimensions a covariance estimated from a few hundred points is poor, and a component
/// mean averages the points' spread across the failure surface away. Throws std::invalid_argument
/// for no points or components < 1.
ImportanceDensity FitImportanceDensity(const std::vector<Eigen::VectorXd>& failures, int components);

struct ImportanceOptions {
  std::int64_t samples = 1000;  ///< M points drawn from the density
  /// The weight of the standard normal itself in the mixture (defensive importance sampling,
  /// Hesterberg 1995), 0 for none: it bounds every weight phi / h by 1 / defensive, so the variance
  /// is finite even where the fitted components miss part of the failure region. On the test
  /// problems of tests/rare it did not help (a rarely drawn defensive point that fails carries a
  /// large weight): off by default.
  double defensive = 0.0;
  double confidence = 0.9;      ///< of the stated two-sided interval
  std::uint64_t seed = 0;       ///< point j's draws: CounterRng(seed, "importance", first_index + j)
  std::int64_t first_index = 0;  ///< the index of the first point (after the points that found the density)
  int batch = 1000;              ///< points per call of the evaluator
};

struct ImportanceSummary {
  /// p_hat = (1/M) sum I(g_j <= 0) phi(u_j) / h(u_j), unbiased for any density that covers the
  /// failure region.
  double probability = 0.0;
  double cov = 0.0;                 ///< the sample standard error over p_hat
  double lower = 0.0, upper = 0.0;  ///< p_hat -/+ z se (the central limit theorem), the lower clamped at 0
  std::int64_t evaluations = 0, failures = 0;
  ImportanceDensity density;  ///< what the points were drawn from (with options.defensive, the standard normal last)
  double effective_sample_size = 0.0;  ///< (sum w)^2 / sum w^2 over the failed points: few means unreliable
  double monte_carlo_equivalent = 0.0;  ///< (1 - p) / (p cov^2)
  std::string status;  ///< "done", "no_failures" (p_hat = 0, no interval), or "incomplete"
};

/// Importance sampling of P[g(u) <= 0] from `density` (mixed with the standard normal, last, by
/// options.defensive): point j is u = centre_c + z, c drawn by the weights (uniform draw 0), z
/// standard normal (draws 1..d), index first_index + j (its SubsetPoint: level -1, chain c, step j);
/// the margins are asked for in batches. Deterministic in (density, options, margins), as
/// RunSubsetSimulation.
ImportanceSummary RunImportanceSampling(int dimension, const ImportanceDensity& density, const ImportanceOptions& options,
                                        const SubsetEvaluator& evaluate);

}  // namespace dasr
