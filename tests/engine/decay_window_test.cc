// The decay window (scenario/decay_window.h) on synthetic signals whose slow rate is known, and the
// Ceres fit over the window it finds (analysis/rate_fit.h): a knock's two-exponential transient
// (the loop's k and a momentum filter's 1/tau), a floor and noise.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "analysis/rate_fit.h"
#include "scenario/decay_window.h"

namespace dasr {
namespace {

constexpr double kH = 0.001;  // [s]

// |e(t)| after a pulse that ends at t0: A (exp(-k s) - exp(-s / tau)) + floor (1 + noise N(0, 1)),
// s = t - t0, sampled every kH over [0, horizon]; the pulse (t in [t0 - 0.05, t0)) is an event.
struct Knock {
  double k = 2.0, tau = 0.2, amplitude = 1e-4, floor = 0.0, noise = 0.0, t0 = 6.05, horizon = 20.0;
};

struct Observed {
  std::vector<double> t, e;
  DecayWindow window{DecayWindow::Options{}};
};

Observed Observe(const Knock& knock, const DecayWindow::Options& options, double settle_s) {
  Observed out{{}, {}, DecayWindow(options)};
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal;
  const long long steps = std::llround(knock.horizon / kH);
  for (long long i = 1; i <= steps; ++i) {
    const double t = static_cast<double>(i) * kH;
    if (t >= knock.t0 - 0.05 && t < knock.t0) out.window.Event(t, settle_s + (knock.t0 - t));
    const double s = std::max(0.0, t - knock.t0);
    const double e = knock.amplitude * (std::exp(-knock.k * s) - std::exp(-s / knock.tau)) +
                     knock.floor * std::abs(1.0 + knock.noise * normal(rng));
    out.window.Add(t, e);
    out.t.push_back(t);
    out.e.push_back(e);
  }
  return out;
}

// The Ceres fit (with a floor) of the samples inside the window.
analysis::RateFit FitInWindow(const Observed& o) {
  std::vector<double> t, e;
  for (std::size_t i = 0; i < o.t.size(); ++i) {
    if (o.t[i] >= o.window.start() && o.t[i] <= o.window.end()) t.push_back(o.t[i]), e.push_back(o.e[i]);
  }
  analysis::RateFitOptions options;
  options.with_floor = true;
  return analysis::FitDecayRate(t, e, options);
}

TEST(DecayWindow, AfterAKnockItStartsPastTheFilterTransientAndEndsAtTheFloor) {
  Knock knock;
  knock.floor = 1e-9;
  knock.noise = 0.3;
  DecayWindow::Options options;
  options.floor = knock.floor;
  const Observed o = Observe(knock, options, 8 * knock.tau);
  ASSERT_TRUE(std::isfinite(o.window.Rate())) << o.window.Reason();
  EXPECT_STREQ(o.window.Reason(), "floor");
  EXPECT_NEAR(o.window.start(), knock.t0 + 8 * knock.tau, 2 * kH);
  // The error reaches 100 x floor when A exp(-k s) = 1e-7: s = ln(1e3) / k (less the floor's own
  // share); the window's last sample is the one whose span, 0.2 s, ends there.
  const double span = options.span_samples * kH;
  EXPECT_NEAR(o.window.end(), knock.t0 + std::log(knock.amplitude / (options.floor_margin * knock.floor)) / knock.k - span, 0.05);
  EXPECT_NEAR(o.window.Rate(), knock.k, 0.01 * knock.k);
  const analysis::RateFit fit = FitInWindow(o);
  ASSERT_TRUE(fit.converged);
  EXPECT_NEAR(fit.k, knock.k, 0.01 * knock.k);
}

TEST(DecayWindow, RecoversTheSlowRateForEveryGainAgainstTheFilter) {
  for (const double k : {1.0, 2.0, 3.0}) {
    Knock knock;
    knock.k = k;
    DecayWindow::Options options;
    const Observed o = Observe(knock, options, 8 * knock.tau);
    ASSERT_TRUE(std::isfinite(o.window.Rate())) << "k = " << k << ": " << o.window.Reason();
    EXPECT_NEAR(o.window.Rate(), k, 0.01 * k) << "k = " << k;
    EXPECT_NEAR(FitInWindow(o).k, k, 0.01 * k) << "k = " << k;
  }
}

TEST(DecayWindow, AWindowFromThePulseWouldMeasureTheRiseNotTheDecay) {
  // The old fixed window (0.5 s from 0.1 s after the pulse) on the same knock: the log-slope there is
  // not the loop's rate. This is what the window finder is for.
  const Knock knock;
  LogSlope fixed;
  for (double t = knock.t0 + 0.1; t < knock.t0 + 0.6; t += kH) {
    const double s = t - knock.t0;
    fixed.Add(t, knock.amplitude * (std::exp(-knock.k * s) - std::exp(-s / knock.tau)));
  }
  EXPECT_GT(std::abs(fixed.Rate() - knock.k), 0.5 * knock.k);
}

TEST(DecayWindow, SaysWhyThereIsNoWindow) {
  DecayWindow::Options options;
  DecayWindow quiet(options);
  for (int i = 1; i < 1000; ++i) quiet.Add(i * kH, 1e-3 * std::exp(-2.0 * i * kH));
  EXPECT_STREQ(quiet.Reason(), "no_event");
  EXPECT_TRUE(std::isnan(quiet.Rate()));

  DecayWindow flat(options);
  flat.Event(0.0);
  for (int i = 1; i < 1000; ++i) flat.Add(i * kH, 1e-14);
  EXPECT_STREQ(flat.Reason(), "at_floor");

  DecayWindow late(options);
  late.Event(0.990);
  for (int i = 1; i <= 1000; ++i) late.Add(i * kH, 1e-3);
  EXPECT_STREQ(late.Reason(), "too_short");
  EXPECT_TRUE(std::isnan(late.start()));

  DecayWindow running(options);
  running.Event(0.0);
  for (int i = 1; i <= 1000; ++i) running.Add(i * kH, 1e-3 * std::exp(-2.0 * i * kH));
  EXPECT_STREQ(running.Reason(), "horizon");
  EXPECT_NEAR(running.Rate(), 2.0, 1e-9);
  EXPECT_DOUBLE_EQ(running.start(), kH);
  EXPECT_NEAR(running.end(), 1.0 - (options.span_samples - 1) * kH, 1e-12);  // the last span is unchecked
}

TEST(DecayWindow, AnEndingEventClosesTheWindowUntilTheNextExcitingOne) {
  DecayWindow w(DecayWindow::Options{});
  w.Event(0.0);
  for (int i = 1; i <= 2000; ++i) {
    if (i == 1000) w.End("balance_arm_singular");
    w.Add(i * kH, 1e-3 * std::exp(-2.0 * i * kH) + (i >= 1000 ? 1e-3 * (i - 1000) * kH : 0.0));  // then it grows
  }
  EXPECT_STREQ(w.Reason(), "balance_arm_singular");
  EXPECT_NEAR(w.end(), 0.999 - (DecayWindow::Options{}.span_samples - 1) * kH, 1e-12);
  EXPECT_NEAR(w.Rate(), 2.0, 1e-9);
  w.Event(2.0);
  w.Add(2.001, 1e-3);
  EXPECT_STREQ(w.Reason(), "too_short");  // a new excitation reopens it
}

TEST(DecayWindow, AHoldingFloorEndsTheWindowWhereTheDecayDeparts) {
  // 1e-3 exp(-2 t) over a floor of 1e-6 the window does not know about: the log-slope falls from
  // 2 /s as the floor shows; the window keeps the exponential.
  DecayWindow w(DecayWindow::Options{});
  w.Event(0.0);
  for (int i = 1; i <= 6000; ++i) w.Add(i * kH, 1e-3 * std::exp(-2.0 * i * kH) + 1e-6);
  EXPECT_STREQ(w.Reason(), "departure");
  EXPECT_NEAR(w.Rate(), 2.0, 0.02);
  EXPECT_LT(w.end(), 3.0);  // where the floor is 1/5 of the exponential
  EXPECT_GT(w.end() - w.start(), 1.0);
}

TEST(DecayWindow, ANewEventDiscardsTheWindowAndANewPeakRestartsIt) {
  DecayWindow w(DecayWindow::Options{});
  w.Event(0.0);
  for (int i = 1; i <= 500; ++i) w.Add(i * kH, 1e-3 * std::exp(-5.0 * i * kH));
  w.Event(0.5);
  for (int i = 501; i <= 2000; ++i) {
    const double s = (i - 500) * kH;
    w.Add(i * kH, 1e-3 * (std::exp(-2.0 * s) - std::exp(-40.0 * s)));  // rises to a peak, then decays at 2
  }
  EXPECT_GE(w.start(), 0.5 + std::log(20.0) / 38.0);  // not before the peak, at s = ln(20) / 38
  EXPECT_NEAR(w.Rate(), 2.0, 0.02);
}

}  // namespace
}  // namespace dasr
