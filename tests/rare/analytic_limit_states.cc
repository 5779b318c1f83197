#include "rare/analytic_limit_states.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fmt/format.h>
#include <numbers>

namespace dasr {
namespace {

double Phi(double x) { return 0.5 * std::erfc(-x / std::numbers::sqrt2); }
double phi(double x) { return std::exp(-0.5 * x * x) / std::sqrt(2.0 * std::numbers::pi); }

// Composite Simpson's rule of f on [a, b] with 2m intervals.
double Simpson(const std::function<double(double)>& f, double a, double b, int m = 20000) {
  const double h = (b - a) / (2 * m);
  double sum = f(a) + f(b);
  for (int i = 1; i < 2 * m; ++i) sum += (i % 2 ? 4.0 : 2.0) * f(a + i * h);
  return sum * h / 3.0;
}

}  // namespace

SubsetEvaluator Evaluator(const LimitState& problem) {
  return [&problem](const std::vector<SubsetPoint>& batch) {
    std::vector<double> g;
    for (const SubsetPoint& p : batch) g.push_back(problem.g(p.u));
    return g;
  };
}

void RepeatedRuns::Add(double estimate, double cov, double lower, double upper, std::int64_t evaluations) {
  estimates_.push_back(estimate);
  covs_.push_back(cov);
  lowers_.push_back(lower);
  uppers_.push_back(upper);
  evaluations_.push_back(evaluations);
}

Repeated RepeatedRuns::Summary(const LimitState& problem, const std::string& label) const {
  Repeated r;
  const double runs = static_cast<double>(estimates_.size());
  double sum = 0.0, sum2 = 0.0;
  for (std::size_t i = 0; i < estimates_.size(); ++i) {
    sum += estimates_[i];
    sum2 += estimates_[i] * estimates_[i];
    r.stated_cov += covs_[i] / runs;
    r.coverage += (lowers_[i] <= problem.probability && problem.probability <= uppers_[i]) ? 1.0 / runs : 0.0;
    r.mean_evaluations += static_cast<double>(evaluations_[i]) / runs;
    r.max_evaluations = std::max(r.max_evaluations, evaluations_[i]);
  }
  r.mean = sum / runs;
  r.observed_cov = std::sqrt(std::max(0.0, sum2 / runs - r.mean * r.mean) * runs / (runs - 1)) / r.mean;
  std::printf("%-12s d=%-3d p=%.4g %s: mean/p=%.3f  cov observed %.3f stated %.3f  90%% coverage %.2f  evaluations mean %.0f max %lld\n",
              problem.name.c_str(), problem.dimension, problem.probability, label.c_str(), r.mean / problem.probability, r.observed_cov,
              r.stated_cov, r.coverage, r.mean_evaluations, static_cast<long long>(r.max_evaluations));
  return r;
}

LimitState LinearLimitState(int d, double beta) {
  return {fmt::format("linear d={}", d), d, [d, beta](const Eigen::VectorXd& u) { return beta - u.sum() / std::sqrt(double(d)); },
          Phi(-beta)};
}

LimitState ParabolicLimitState() {
  return {"parabolic", 2,
          [](const Eigen::VectorXd& u) {
            return 5.0 - 0.2 * (u[0] - u[1]) * (u[0] - u[1]) - (u[0] + u[1]) / std::numbers::sqrt2;
          },
          Simpson([](double v) { return phi(v) * Phi(0.4 * v * v - 5.0); }, -12.0, 12.0)};
}

LimitState FourBranchLimitState() {
  return {"four-branch", 2,
          [](const Eigen::VectorXd& u) {
            const double a = 3.0 + 0.1 * (u[0] - u[1]) * (u[0] - u[1]), s = (u[0] + u[1]) / std::numbers::sqrt2;
            const double c = 7.0 / std::numbers::sqrt2;
            return std::min({a - s, a + s, (u[0] - u[1]) + c, (u[1] - u[0]) + c});
          },
          2.0 * Phi(-3.5) + Simpson([](double v) { return phi(v) * 2.0 * Phi(-(3.0 + 0.2 * v * v)); }, -3.5, 3.5)};
}

}  // namespace dasr
