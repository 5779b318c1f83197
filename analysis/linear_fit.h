#pragma once

#include <vector>

namespace dasr::analysis {

/// y = alpha x + beta by least squares, with two-sided Student-t intervals at `confidence`.
struct LineFit {
  double alpha = 0, alpha_lower = 0, alpha_upper = 0;
  double beta = 0, beta_lower = 0, beta_upper = 0;
  double residual_sd = 0;
  int n = 0;
  bool valid = false;  ///< at least 3 points and x not constant
  double x_mean = 0, sxx = 0, t_quantile = 0;  ///< what the band of the mean line needs

  /// Half-width of the two-sided interval at `confidence` for the mean of y at x (the fitted line's
  /// confidence band): t s sqrt(1/n + (x - x_mean)^2 / sxx).
  double BandHalfWidth(double x) const;
};
LineFit FitLine(const std::vector<double>& x, const std::vector<double>& y, double confidence);

}  // namespace dasr::analysis
