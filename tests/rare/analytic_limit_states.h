#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "rare/subset_simulation.h"

namespace dasr {

/// A limit state g(u) in d standard normals (failure: g <= 0) with its exact failure probability:
/// the rare-event estimators' test problems (Au & Beck 2001; Papaioannou et al. 2015).
struct LimitState {
  std::string name;
  int dimension = 0;
  std::function<double(const Eigen::VectorXd& u)> g;
  double probability = 0.0;  ///< P[g(u) <= 0], in closed form or by quadrature to ~1e-12 relative
};

/// The estimator's evaluator for `problem`: g of each point of the batch.
SubsetEvaluator Evaluator(const LimitState& problem);

/// What repeated runs of an estimator on one problem show.
struct Repeated {
  double mean = 0.0, observed_cov = 0.0, stated_cov = 0.0, coverage = 0.0, mean_evaluations = 0.0;
  std::int64_t max_evaluations = 0;
};

/// Collects runs (each its estimate, stated coefficient of variation, interval and evaluations).
class RepeatedRuns {
 public:
  void Add(double estimate, double cov, double lower, double upper, std::int64_t evaluations);
  /// The summary against the truth, printed as one line headed `label`.
  Repeated Summary(const LimitState& problem, const std::string& label) const;

 private:
  std::vector<double> estimates_, covs_, lowers_, uppers_;
  std::vector<std::int64_t> evaluations_;
};

/// g = beta - sum(u) / sqrt(d): p = Phi(-beta).
LimitState LinearLimitState(int d, double beta);
/// g = 5 - 0.2 (u1 - u2)^2 - (u1 + u2) / sqrt(2): p = int phi(v) Phi(0.4 v^2 - 5) dv, by quadrature.
LimitState ParabolicLimitState();
/// The four-branch series system, g = min(3 + 0.1 (u1 - u2)^2 -/+ (u1 + u2) / sqrt 2,
/// +/-(u1 - u2) + 7 / sqrt 2): p = 2 Phi(-3.5) + int_{|v| < 3.5} phi(v) 2 Phi(-(3 + 0.2 v^2)) dv.
LimitState FourBranchLimitState();

}  // namespace dasr
