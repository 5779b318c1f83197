#pragma once

#include <vector>

namespace dasr::analysis {

struct RateFitOptions {
  bool with_floor = false;  ///< fit |e| = A exp(-k (t - t0)) + floor instead of A exp(-k (t - t0))
  double huber_delta = 0.5; ///< Huber loss scale on the log residuals (0.5: outliers beyond a factor 1.65)
};

/// A fit of an error's decay, the one the paper proves outside singular regions.
struct RateFit {
  bool converged = false;
  double k = 0.0;         ///< identified rate [1/s]
  double k_se = 0.0;      ///< its standard error: ceres::Covariance scaled by the residual variance
  double amplitude = 0.0; ///< A
  double floor = 0.0;     ///< the floor, if fitted
  double rms_log_residual = 0.0;  ///< fit quality: RMS of ln(model) - ln(|e|)
  int samples = 0;
};

/// Fits |e(t)| = A exp(-k (t - t[0])) (+ floor) to positive samples by robust (Huber) least squares
/// on ln|e| with Ceres. Samples <= 0 are skipped. Thread-safe.
RateFit FitDecayRate(const std::vector<double>& t, const std::vector<double>& error, const RateFitOptions& options = {});

/// The rate a zero-order-hold law e_(n+1) = (1 - k h) e_n realises: -ln(1 - k h) / h.
double RealisedRate(double gain, double period);
/// Its inverse: the gain k that realises `rate` with period h, (1 - exp(-rate h)) / h.
double GainForRate(double rate, double period);

}  // namespace dasr::analysis
