#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace dasr {

/// Subset simulation (Au & Beck 2001, "Estimation of small failure probabilities in high dimensions
/// by subset simulation", Prob. Eng. Mech. 16) of P[g(u) <= 0], u in R^d standard normal.
struct SubsetOptions {
  /// How a chain moves within a level. kAdaptiveConditional (the default): the adaptive conditional
  /// sampling of Papaioannou, Betz, Zwirglmaier & Straub (2015, Prob. Eng. Mech. 41, sec. 4.2):
  /// the candidate v_j = rho_j u_j + sigma_j w_j, w standard normal, sigma_j = min(1, lambda s_j)
  /// with s_j the seeds' sample standard deviation and rho_j = sqrt(1 - sigma_j^2), so that the
  /// standard normal stays invariant with no component-wise test; lambda starts at 0.6 and after each
  /// step of all chains moves by (acceptance - 0.44) / sqrt(i) in log, i the step within the level
  /// (the paper adapts after each group of chains; a step is the batch that runs in parallel here).
  /// kModifiedMetropolis: Au & Beck's component-wise modified Metropolis (sec. 4): component j of the
  /// candidate is u_j + w, w uniform in [-a, a], kept with probability min(1, phi(u_j + w) / phi(u_j)).
  enum class Sampler { kAdaptiveConditional, kModifiedMetropolis };
  Sampler sampler = Sampler::kAdaptiveConditional;
  int samples_per_level = 1000;  ///< N: points per level (the first level's are independent)
  double p0 = 0.1;               ///< the conditional probability of each intermediate level
  int max_levels = 10;           ///< levels in all, the Monte Carlo one included
  std::uint64_t seed = 0;        ///< of the Markov chains' draws (stream "subset.mcmc", one per point)
  /// kModifiedMetropolis: the half-width a of each component's uniform proposal (Au & Beck: 1).
  double proposal_half_width = 1.0;
  double confidence = 0.9;  ///< of the stated two-sided interval
  /// The first level's point `index` (0 <= index < N), standard normal: a campaign's design point.
  /// Empty: CounterRng(seed, "subset.level0", index) normals.
  std::function<void(std::int64_t index, Eigen::VectorXd* u)> first_level_point;
};

/// One point the algorithm asks to evaluate. Its index is a pure function of (level, chain, step):
/// level 0 holds 0..N-1 (step 0, chain = index); level l >= 1 holds
/// N + (l-1)(N - Nc) + (step-1) Nc + chain, Nc = p0 N chains of 1/p0 states each, state 0 being the
/// seed (a point of the level below, not evaluated again).
struct SubsetPoint {
  std::int64_t index = 0;
  int level = 0, chain = 0, step = 0;
  std::int64_t parent = -1;  ///< the index of the chain state it was proposed from; -1 on level 0
  Eigen::VectorXd u;
};

/// The margins g of a batch of points (g <= 0: failed; NaN counts as -infinity), in the batch's
/// order. Called serially; it may evaluate the batch in parallel. Returning fewer margins than
/// points stops the algorithm there (a ledger-only evaluator that lacks a row).
using SubsetEvaluator = std::function<std::vector<double>(const std::vector<SubsetPoint>& batch)>;

/// One level: its samples, the threshold its p0-quantile sets for the next, and the conditional
/// probability P[g <= threshold | previous level].
struct SubsetLevel {
  double threshold = 0.0;     ///< b_l: midway between the Nc-th and (Nc+1)-th lowest margin; 0 at the last
  double probability = 0.0;   ///< P_l: p0 at an intermediate level, N_f / N at the last
  double gamma = 0.0;         ///< the chain correlation factor (Au & Beck eq. 29), 0 on level 0
  double cov = 0.0;           ///< delta_l = sqrt((1 - P_l) / (N P_l) (1 + gamma_l))  (eq. 28)
  double acceptance = 0.0;    ///< fraction of the chains' moves accepted (NaN on level 0)
  std::int64_t evaluations = 0;  ///< points evaluated up to and including this level
};

struct SubsetSummary {
  double probability = 0.0;  ///< p_hat = p0^(m-1) N_f / N
  double cov = 0.0;          ///< sqrt(sum of delta_l^2) (levels taken as uncorrelated, Au & Beck sec. 6.3)
  double lower = 0.0, upper = 0.0;  ///< p_hat exp(-/+ z s), s^2 = ln(1 + cov^2): a lognormal interval
  std::int64_t evaluations = 0;
  /// The plain-Monte-Carlo trials that give the same coefficient of variation: (1 - p) / (p cov^2).
  double monte_carlo_equivalent = 0.0;
  std::vector<SubsetLevel> levels;
  /// The last level's distinct failed points (g <= 0), by index, and their points u.
  std::vector<std::int64_t> failures;
  std::vector<Eigen::VectorXd> failure_points;
  /// The failed point nearest the origin (the most probable failure point sampled), -1 if none.
  std::int64_t most_probable_failure = -1;
  double most_probable_failure_norm = 0.0;  ///< its |u|
  /// "converged": the last level reached g <= 0; "max_levels": it did not (p_hat is then an upper
  /// level's share, or 0); "incomplete": the evaluator returned fewer margins than asked.
  std::string status;
};

/// Throws std::invalid_argument unless 0 < p0 < 1 with p0 N and 1 / p0 whole numbers, N >= 2,
/// max_levels >= 1, dimension >= 1.
void CheckSubsetOptions(const SubsetOptions& options, int dimension);

/// The most points a run of `options` evaluates (every level, every move).
std::int64_t SubsetMaxEvaluations(const SubsetOptions& options);

/// Runs subset simulation in `dimension` standard normals. Deterministic: the points asked for and
/// the summary are pure functions of (options, the margins returned), whatever the evaluator's
/// parallelism, so a run resumed from stored margins asks for the same points. Each step of the
/// level's chains is one batch; a candidate (options.sampler) becomes the chain's state iff
/// g <= b_l. A candidate equal to its parent (every modified Metropolis component rejected) is not
/// evaluated.
SubsetSummary RunSubsetSimulation(int dimension, const SubsetOptions& options, const SubsetEvaluator& evaluate);

}  // namespace dasr
