#pragma once

#include <algorithm>
#include <cstdio>
#include <string>

namespace dasr::testing {

/// Tracks the worst disagreement of one comparison over a test and prints it when the test ends,
/// so that the log states the agreement actually measured, not only that a tolerance held.
class Agreement {
 public:
  Agreement(std::string what, double tolerance) : what_(std::move(what)), tolerance_(tolerance) {}
  ~Agreement() { std::printf("agreement: %-58s worst %.3e (tolerance %.0e)\n", what_.c_str(), worst_, tolerance_); }
  /// Records `error` and returns it.
  double operator()(double error) {
    worst_ = std::max(worst_, error);
    return error;
  }

 private:
  std::string what_;
  double tolerance_;
  double worst_ = 0.0;
};

}  // namespace dasr::testing
