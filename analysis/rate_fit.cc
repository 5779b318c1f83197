#include "analysis/rate_fit.h"

#include <ceres/ceres.h>

#include <cmath>

namespace dasr::analysis {
namespace {

// ln(A exp(-k tau) + f) - ln y with p = (ln A, k) and f >= 0.
struct LogDecayResidual {
  LogDecayResidual(double tau, double y) : tau(tau), log_y(std::log(y)) {}
  template <typename T>
  bool operator()(const T* p, const T* f, T* r) const {
    r[0] = log(exp(p[0] - p[1] * tau) + f[0]) - log_y;
    return true;
  }
  double tau, log_y;
};

}  // namespace

RateFit FitDecayRate(const std::vector<double>& t, const std::vector<double>& error, const RateFitOptions& options) {
  RateFit fit;
  std::vector<double> tau, y;
  for (std::size_t i = 0; i < t.size() && i < error.size(); ++i) {
    if (error[i] > 0 && std::isfinite(error[i])) {
      tau.push_back(t[i] - t.front());
      y.push_back(error[i]);
    }
  }
  fit.samples = static_cast<int>(y.size());
  const int parameters = options.with_floor ? 3 : 2;
  if (fit.samples <= parameters) return fit;
  // Start from the straight line through the first and last samples in log space.
  double p[2] = {std::log(y.front()), -(std::log(y.back()) - std::log(y.front())) / std::max(tau.back(), 1e-12)};
  double f[1] = {options.with_floor ? 0.01 * y.back() : 0.0};
  ceres::Problem problem;
  for (std::size_t i = 0; i < y.size(); ++i) {
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<LogDecayResidual, 1, 2, 1>(new LogDecayResidual(tau[i], y[i])),
                             new ceres::HuberLoss(options.huber_delta), p, f);
  }
  if (options.with_floor) {
    problem.SetParameterLowerBound(f, 0, 0.0);
  } else {
    problem.SetParameterBlockConstant(f);
  }
  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::DENSE_QR;
  solver.max_num_iterations = 200;
  solver.function_tolerance = 1e-14;
  solver.parameter_tolerance = 1e-14;
  solver.gradient_tolerance = 1e-16;
  ceres::Solver::Summary summary;
  ceres::Solve(solver, &problem, &summary);
  fit.converged = summary.IsSolutionUsable();
  fit.amplitude = std::exp(p[0]);
  fit.k = p[1];
  fit.floor = f[0];
  fit.rms_log_residual = std::sqrt(2.0 * summary.final_cost / y.size());
  // Standard error: Ceres' covariance is the unscaled (J^T J)^-1; scale by sigma^2 = 2 cost / (n - p).
  ceres::Covariance::Options cov_options;
  ceres::Covariance covariance(cov_options);
  std::vector<std::pair<const double*, const double*>> blocks = {{p, p}};
  if (covariance.Compute(blocks, &problem)) {
    double c[4];
    covariance.GetCovarianceBlock(p, p, c);
    const double sigma2 = 2.0 * summary.final_cost / (fit.samples - parameters);
    fit.k_se = std::sqrt(c[3] * sigma2);
  }
  return fit;
}

double RealisedRate(double gain, double period) { return -std::log(1.0 - gain * period) / period; }

double GainForRate(double rate, double period) { return (1.0 - std::exp(-rate * period)) / period; }

}  // namespace dasr::analysis
