#include "rare/analytic_limit_states.h"

#include <algorithm>
#include <cmath>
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
