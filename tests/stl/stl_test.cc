// Requirements over time: the parser, the online monitor against hand-computed robustness, and
// properties against an independent offline evaluator of the definitions (stored trace, recursion).
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "stl/formula.h"
#include "stl/monitor.h"

namespace dasr::stl {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The robustness of `text` by the online monitor over x (ee_position_error_m) and y
// (base_position_error_m), one sample per period of h = 1 s.
double Online(const std::string& text, const std::vector<double>& x, const std::vector<double>& y = {},
              const Anchors& anchors = {}) {
  const Formula f = Formula::Parse(text);
  Anchors a = anchors;
  if (a.end == 0.0) a.end = static_cast<double>(x.size());  // the run's end: its last sample
  Monitor m(f, a, 1.0);
  for (std::size_t k = 0; k < x.size(); ++k) {
    MetricSamples s;
    s.ee_position_error_m = x[k];
    s.base_position_error_m = y.empty() ? 0.0 : y[k];
    m.Add(s);
  }
  return m.Finish();
}

TEST(Formula, ParsesTheIssuesExamples) {
  for (const char* text : {"always[12, 20] ee_position_error_m < 1e-6",
                           "always[t_pulse + 3, t_pulse + 8] base_position_error_m < 1e-4",
                           "always[0, 20] (sigma_min_Jm < 0.05 -> eventually[0, 2] sigma_min_Jm > 0.05)",
                           "not (ee_position_error_m > 1 or log(base_attitude_error_deg) < -3) and joint_rate_rad_s <= 2",
                           "ee_position_error_m < 1 until[0.5, t_end - 1] wheel_speed_rad_s >= 3"}) {
    EXPECT_NO_THROW(Formula::Parse(text)) << text;
  }
  const Formula f = Formula::Parse("always[0, 20] (sigma_min_Jm < 0.05 -> eventually[0, 2] sigma_min_Jm > 0.05)");
  EXPECT_TRUE(f.Reads("sigma_min_Jm"));
  EXPECT_FALSE(f.Reads("sigma_min_JTwb"));
  EXPECT_FALSE(f.UsesPulse());
  EXPECT_TRUE(Formula::Parse("always[t_pulse, t_pulse_end] ee_position_error_m < 1").UsesPulse());
}

// The position (0-based) of the error, and its message, for `text`.
std::pair<std::size_t, std::string> ErrorOf(const std::string& text) {
  try {
    Formula::Parse(text);
  } catch (const ParseError& e) {
    return {e.position(), e.what()};
  }
  ADD_FAILURE() << "no error for " << text;
  return {0, ""};
}

TEST(Formula, NamesThePositionOfAnError) {
  EXPECT_EQ(ErrorOf("always[0, 2] ee_position_eror_m < 1").first, 13u);
  EXPECT_NE(ErrorOf("always[0, 2] ee_position_eror_m < 1").second.find("known: ee_position_error_m, "), std::string::npos);
  EXPECT_EQ(ErrorOf("always[0 2] ee_position_error_m < 1").first, 9u);
  EXPECT_EQ(ErrorOf("always[3, 2] ee_position_error_m < 1").first, 10u);
  EXPECT_EQ(ErrorOf("always[0, 2] ee_position_error_m = 1").first, 33u);
  EXPECT_EQ(ErrorOf("ee_position_error_m < 1 and").first, 27u);
  EXPECT_EQ(ErrorOf("(ee_position_error_m < 1").first, 24u);
  EXPECT_EQ(ErrorOf("ee_position_error_m < 1 )").first, 24u);
  EXPECT_EQ(ErrorOf("always[t_pulsee, 2] ee_position_error_m < 1").first, 7u);
  EXPECT_EQ(ErrorOf("always[-1, 2] ee_position_error_m < 1").first, 7u);
  const std::string deep = std::string(500, '(') + "ee_position_error_m < 1" + std::string(500, ')');
  EXPECT_NE(ErrorOf(deep).second.find("nested more than 100 deep"), std::string::npos);
  EXPECT_NE(ErrorOf("always[0, 1e999] ee_position_error_m < 1").second.find("expected a number"), std::string::npos);
}


// x = 1, 5, 2, 8, 3 at t = 1..5; the trace's t = 0 takes the first value: 1, 1, 5, 2, 8, 3.
const std::vector<double> kX = {1, 5, 2, 8, 3};

TEST(Monitor, MatchesHandComputedRobustness) {
  EXPECT_EQ(Online("always[1, 3] ee_position_error_m < 10", kX), 10.0 - 5.0);
  EXPECT_EQ(Online("eventually[2, 5] ee_position_error_m > 4", kX), 8.0 - 4.0);
  EXPECT_EQ(Online("ee_position_error_m > 4", kX), 1.0 - 4.0);  // at t = 0
  EXPECT_EQ(Online("not always[0, 5] ee_position_error_m < 10", kX), -(10.0 - 8.0));
  // At t = 0..5: max(x - 6, max(x(t), x(t + 1)) - 2) = -1, 3, 3, 6, 6, 1 (beyond the end x holds 3).
  EXPECT_EQ(Online("always[0, 5] (ee_position_error_m < 6 -> eventually[0, 1] ee_position_error_m > 2)", kX), -1.0);
  // t' = 1..3: min(x(t') - 7, min over [0, t'] of 6 - x) = min(-6, 5), min(-2, 1), min(-5, 1).
  EXPECT_EQ(Online("ee_position_error_m < 6 until[1, 3] ee_position_error_m > 7", kX), -2.0);
  // t' = 4 joins: min(8 - 7, min(5, 5, 1, 4, -2)) = -2: the left side must hold through t' itself.
  EXPECT_EQ(Online("ee_position_error_m < 6 until[1, 4] ee_position_error_m > 7", kX), -2.0);
  EXPECT_EQ(Online("ee_position_error_m < 9 until[1, 4] ee_position_error_m > 7", kX), 1.0);
  // The case rapidcheck found while the monotone deque took its new entry before dropping the old
  // one, a full ring overwriting its front: psi(t') = -1.5, -1.5, -0.5 for t' = 2, 3, 4.
  EXPECT_EQ(Online("(ee_position_error_m > 0) until[2, 4] (not (eventually[2, 3] (ee_position_error_m > 3)))",
                   {0.5, 0.5, 0.5, 0.5, 4.5, 3.5, 0.5}),
            -0.5);
  EXPECT_DOUBLE_EQ(Online("always[0, 5] log(ee_position_error_m) < 1", kX), 1.0 - std::log10(8.0));
  EXPECT_DOUBLE_EQ(Online("eventually[0, 5] log(ee_position_error_m) > -1", {1e-3, 1e-2, 1e-4}), -2.0 + 1.0);
  EXPECT_EQ(Online("always[0, 5] ee_position_error_m < 10 and eventually[0, 5] base_position_error_m > 1", kX,
                   {0, 0, 3, 0, 0}),
            std::min(2.0, 2.0));
  EXPECT_EQ(Online("always[0, 5] ee_position_error_m < 10 or eventually[0, 5] base_position_error_m > 1", kX,
                   {0, 0, 4, 0, 0}),
            3.0);
}

TEST(Monitor, CutsAWindowBeyondTheRunToTheRun) {
  // A window of 1e300 s over a 5-s run: the same as one that ends just after the run, and cheap.
  EXPECT_EQ(Online("always[0, 1e300] ee_position_error_m < 10", kX), 2.0);
  EXPECT_EQ(Online("eventually[1e300, 1e301] ee_position_error_m > 0", kX), 3.0);
  EXPECT_EQ(Online("ee_position_error_m < 6 until[0, 1e300] ee_position_error_m > 7", kX), -2.0);
}

TEST(Monitor, ResolvesAnchorsAndWindowsBeyondTheEnd) {
  Anchors a;
  a.has_pulse = true;
  a.pulse = 2.0;
  a.pulse_end = 2.5;
  a.end = 5.0;
  EXPECT_EQ(Online("always[t_pulse + 1, t_pulse + 2] ee_position_error_m < 10", kX, {}, a), 10.0 - 8.0);
  EXPECT_EQ(Online("always[t_pulse_end, t_end] ee_position_error_m < 10", kX, {}, a), 10.0 - 8.0);  // [2.5, 5]: t = 3..5
  EXPECT_EQ(Online("always[t_pulse_end + 2, t_end] ee_position_error_m < 10", kX, {}, a), 10.0 - 3.0);  // [4.5, 5]: t = 5
  EXPECT_EQ(Online("always[t_pulse - 9, 1] ee_position_error_m < 10", kX, {}, a), 10.0 - 1.0);  // clipped at 0
  EXPECT_EQ(Online("eventually[7, 9] ee_position_error_m > 0", kX), 3.0);  // the last sample held
  EXPECT_EQ(Online("always[0, 0.5] ee_position_error_m < 10", kX), 9.0);  // [0, 0.5]: t = 0 only
}

// ---- An independent evaluator: the definitions, recursively, over the stored trace. ----

struct Trace {
  std::vector<double> x, y;  // t = 0..N, t = 0 a copy of t = 1
  double At(const std::vector<double>& v, long long k) const { return v[static_cast<std::size_t>(std::min<long long>(k, v.size() - 1))]; }
};

double Value(const Node& n, const Trace& tr, long long k) {
  const double v = n.signal == 0 ? tr.At(tr.x, k) : tr.At(tr.y, k);
  return n.log ? std::log10(std::max(v, std::numeric_limits<double>::min())) : v;
}

// [lo, hi] in whole samples of h = 1 s (the tests use integer windows without anchors).
long long Lo(const Node& n) { return static_cast<long long>(std::ceil(n.a.offset)); }
long long Hi(const Node& n) { return static_cast<long long>(std::floor(n.b.offset)); }

double Rho(const Node& n, const Trace& tr, long long t) {
  using K = Node::Kind;
  switch (n.kind) {
    case K::kAtom: return n.below ? n.threshold - Value(n, tr, t) : Value(n, tr, t) - n.threshold;
    case K::kNot: return -Rho(*n.children[0], tr, t);
    case K::kAnd: return std::min(Rho(*n.children[0], tr, t), Rho(*n.children[1], tr, t));
    case K::kOr: return std::max(Rho(*n.children[0], tr, t), Rho(*n.children[1], tr, t));
    case K::kImplies: return std::max(-Rho(*n.children[0], tr, t), Rho(*n.children[1], tr, t));
    case K::kAlways:
    case K::kEventually: {
      double r = n.kind == K::kAlways ? kInf : -kInf;
      for (long long k = t + Lo(n); k <= t + Hi(n); ++k) {
        const double c = Rho(*n.children[0], tr, k);
        r = n.kind == K::kAlways ? std::min(r, c) : std::max(r, c);
      }
      return r;
    }
    case K::kUntil: {
      double r = -kInf;
      for (long long k = t + Lo(n); k <= t + Hi(n); ++k) {
        double f = kInf;
        for (long long i = t; i <= k; ++i) f = std::min(f, Rho(*n.children[0], tr, i));
        r = std::max(r, std::min(Rho(*n.children[1], tr, k), f));
      }
      return r;
    }
  }
  return 0.0;
}

// The Boolean semantics, by the same definitions in truth values.
bool Sat(const Node& n, const Trace& tr, long long t) {
  using K = Node::Kind;
  switch (n.kind) {
    case K::kAtom: return n.below ? Value(n, tr, t) < n.threshold : Value(n, tr, t) > n.threshold;
    case K::kNot: return !Sat(*n.children[0], tr, t);
    case K::kAnd: return Sat(*n.children[0], tr, t) && Sat(*n.children[1], tr, t);
    case K::kOr: return Sat(*n.children[0], tr, t) || Sat(*n.children[1], tr, t);
    case K::kImplies: return !Sat(*n.children[0], tr, t) || Sat(*n.children[1], tr, t);
    case K::kAlways:
    case K::kEventually: {
      const bool all = n.kind == K::kAlways;
      for (long long k = t + Lo(n); k <= t + Hi(n); ++k) {
        if (Sat(*n.children[0], tr, k) != all) return !all;
      }
      return all;
    }
    case K::kUntil:
      for (long long k = t + Lo(n); k <= t + Hi(n); ++k) {
        bool f = true;
        for (long long i = t; i <= k; ++i) f = f && Sat(*n.children[0], tr, i);
        if (f && Sat(*n.children[1], tr, k)) return true;
      }
      return false;
  }
  return false;
}

// A random formula of depth <= `depth` over x and y with integer thresholds and windows.
rc::Gen<std::string> GenFormula(int depth) {
  const auto atom = rc::gen::apply(
      [](int signal, int op, int c, bool log) {
        const std::string s = signal == 0 ? "ee_position_error_m" : "base_position_error_m";
        return (log ? "log(" + s + ")" : s) + (op == 0 ? " < " : " > ") + std::to_string(log ? c / 4 : c);  // 0..2 decades
      },
      rc::gen::inRange(0, 2), rc::gen::inRange(0, 2), rc::gen::inRange(0, 10), rc::gen::arbitrary<bool>());
  if (depth == 0) return atom;
  const auto sub = rc::gen::lazy([depth] { return GenFormula(depth - 1); });
  const auto window = rc::gen::apply([](int a, int w) { return "[" + std::to_string(a) + ", " + std::to_string(a + w) + "]"; },
                                     rc::gen::inRange(0, 4), rc::gen::inRange(0, 4));
  return rc::gen::oneOf(
      atom, rc::gen::map(sub, [](std::string f) { return "not (" + f + ")"; }),
      rc::gen::apply([](std::string a, int op, std::string b) {
        return "(" + a + ") " + (op == 0 ? "and" : op == 1 ? "or" : "->") + " (" + b + ")";
      }, sub, rc::gen::inRange(0, 3), sub),
      rc::gen::apply([](int op, std::string w, std::string f) { return std::string(op == 0 ? "always" : "eventually") + w + " (" + f + ")"; },
                     rc::gen::inRange(0, 2), window, sub),
      rc::gen::apply([](std::string a, std::string w, std::string b) { return "(" + a + ") until" + w + " (" + b + ")"; },
                     sub, window, sub));
}

// A signal of n samples, each k + 1/2 for k in 0..19: no sample meets an integer threshold, nor its
// log10 an integer number of decades, so no robustness is 0.
rc::Gen<std::vector<double>> GenSignal(int n) {
  return rc::gen::container<std::vector<double>>(
      static_cast<std::size_t>(n), rc::gen::map(rc::gen::inRange(0, 20), [](int k) { return k + 0.5; }));
}

Trace TraceOf(const std::vector<double>& x, const std::vector<double>& y) {
  Trace tr{x, y};
  tr.x.insert(tr.x.begin(), x.front());
  tr.y.insert(tr.y.begin(), y.front());
  return tr;
}

RC_GTEST_PROP(MonitorProperty, EqualsTheOfflineDefinitions, ()) {
  const std::string text = *GenFormula(3);
  const int n = *rc::gen::inRange(1, 12);
  const std::vector<double> x = *GenSignal(n), y = *GenSignal(n);
  const Formula f = Formula::Parse(text);
  RC_ASSERT(Online(text, x, y) == Rho(f.root(), TraceOf(x, y), 0));
}

RC_GTEST_PROP(MonitorProperty, IsPositiveIffTheFormulaHolds, ()) {
  const std::string text = *GenFormula(3);
  const int n = *rc::gen::inRange(1, 12);
  const std::vector<double> x = *GenSignal(n), y = *GenSignal(n);
  const Formula f = Formula::Parse(text);
  const double rho = Online(text, x, y);
  RC_ASSERT(rho != 0.0);
  RC_ASSERT((rho > 0.0) == Sat(f.root(), TraceOf(x, y), 0));
}

RC_GTEST_PROP(MonitorProperty, NegationFlipsTheSign, ()) {
  const std::string text = *GenFormula(3);
  const int n = *rc::gen::inRange(1, 12);
  const std::vector<double> x = *GenSignal(n), y = *GenSignal(n);
  RC_ASSERT(Online("not (" + text + ")", x, y) == -Online(text, x, y));
}

RC_GTEST_PROP(MonitorProperty, AlwaysOfAConstantOffsetSignalIsTheOffset, ()) {
  const double c = *rc::gen::inRange(-1000, 1000) / 8.0, offset = *rc::gen::inRange(-1000, 1000) / 16.0;
  const int a = *rc::gen::inRange(0, 10), w = *rc::gen::inRange(0, 10), n = *rc::gen::inRange(1, 30);
  const std::vector<double> x(static_cast<std::size_t>(n), c - offset);
  const std::string window = "[" + std::to_string(a) + ", " + std::to_string(a + w) + "]";
  RC_ASSERT(Online("always" + window + " ee_position_error_m < " + std::to_string(c), x) == offset);
  RC_ASSERT(Online("always" + window + " ee_position_error_m > " + std::to_string(c), x) == -offset);
}

}  // namespace
}  // namespace dasr::stl
