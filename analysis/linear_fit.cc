#include "analysis/linear_fit.h"

#include <boost/math/distributions/students_t.hpp>
#include <cmath>

namespace dasr::analysis {

LineFit FitLine(const std::vector<double>& x, const std::vector<double>& y, double confidence) {
  LineFit f;
  f.n = static_cast<int>(std::min(x.size(), y.size()));
  if (f.n < 3) return f;
  double mx = 0, my = 0;
  for (int i = 0; i < f.n; ++i) mx += x[i], my += y[i];
  mx /= f.n, my /= f.n;
  double sxx = 0, sxy = 0;
  for (int i = 0; i < f.n; ++i) sxx += (x[i] - mx) * (x[i] - mx), sxy += (x[i] - mx) * (y[i] - my);
  if (!(sxx > 0)) return f;
  f.alpha = sxy / sxx;
  f.beta = my - f.alpha * mx;
  double ss = 0;
  for (int i = 0; i < f.n; ++i) ss += std::pow(y[i] - f.alpha * x[i] - f.beta, 2);
  f.residual_sd = std::sqrt(ss / (f.n - 2));
  const double t = boost::math::quantile(boost::math::students_t(f.n - 2.0), 0.5 + confidence / 2);
  const double se_alpha = f.residual_sd / std::sqrt(sxx);
  const double se_beta = f.residual_sd * std::sqrt(1.0 / f.n + mx * mx / sxx);
  f.alpha_lower = f.alpha - t * se_alpha, f.alpha_upper = f.alpha + t * se_alpha;
  f.beta_lower = f.beta - t * se_beta, f.beta_upper = f.beta + t * se_beta;
  f.x_mean = mx, f.sxx = sxx, f.t_quantile = t;
  f.valid = true;
  return f;
}

double LineFit::BandHalfWidth(double x) const {
  return t_quantile * residual_sd * std::sqrt(1.0 / n + (x - x_mean) * (x - x_mean) / sxx);
}

}  // namespace dasr::analysis
