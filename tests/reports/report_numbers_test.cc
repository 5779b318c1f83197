// How the report prints numbers and sorts failures, each against a direct computation: values read
// back against the comparison itself, the signals against the series header.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <random>

#include "campaign/metrics.h"
#include "reports/failure_analysis.h"
#include "reports/report_figures.h"
#include "reports/report_numbers.h"
#include "scenario/series_csv.h"

namespace dasr {
namespace {

Requirement Req(const std::string& metric, const std::string& op, double value) {
  return {metric, op, value, metric + " " + op + " " + std::to_string(value), MetricIndex(metric), nullptr};
}

// Whether `x` <op> `value`, written out rather than through Requirement::Holds.
bool Compare(double x, const std::string& op, double value) {
  return op == "<" ? x < value : op == "<=" ? x <= value : op == ">" ? x > value : x >= value;
}

TEST(ReportFormatNumber, IntegersInFullOtherValuesInFourDigits) {
  EXPECT_EQ(FormatNumber(20000.0), "20000");
  EXPECT_EQ(FormatNumber(10000.0), "10000");
  EXPECT_EQ(FormatNumber(500.0), "500");
  EXPECT_EQ(FormatNumber(0.0), "0");
  EXPECT_EQ(FormatNumber(-3.0), "-3");
  EXPECT_EQ(FormatNumber(123456789012.0), "123456789012");
  EXPECT_EQ(FormatNumber(19999.5), "19999.5");  // a mean of counts: no exponent either
  EXPECT_EQ(FormatNumber(0.1032), "0.1032");
  EXPECT_EQ(FormatNumber(4.6452008688015821e-07), "4.645e-07");
  EXPECT_EQ(FormatNumber(1e20), "1e+20");
  EXPECT_EQ(FormatNumber(std::nan("")), "-");
  EXPECT_EQ(FormatNumber(INFINITY), "-");
}

TEST(ReportFormatAgainst, AFailingValueNeverReadsAsItsThreshold) {
  // The case of tests/data/campaigns/many_failures.toml, trial 9.
  const std::vector<Requirement> position = {Req("max_position_error_m", "<", 4.645e-7)};
  EXPECT_EQ(FormatAgainst(4.6452008688015821e-07, "max_position_error_m", position), "4.6452e-07");
  EXPECT_EQ(FormatAgainst(3.2406806550836931e-07, "max_position_error_m", position), "3.241e-07");  // far: four digits
  EXPECT_EQ(FormatAgainst(2.0000001, "steps", {Req("steps", ">", 2.0)}), "2.0000001");
  EXPECT_EQ(FormatAgainst(2.0, "steps", {Req("steps", ">", 2.0)}), "2");  // equal, and printed equal
  EXPECT_EQ(FormatAgainst(1.99999999, "steps", {Req("steps", ">=", 2.0)}), "1.99999999");
  EXPECT_EQ(FormatAgainst(4.6452e-7, "other_metric", position), "4.645e-07");  // no requirement on it

  // Random values within a few ulps to a few percent of random thresholds, every operator: the
  // printed value, read back, compares with the threshold as the value does, and is the threshold
  // only where the value is.
  std::mt19937_64 rng(15);
  std::uniform_real_distribution<double> exponent(-15.0, 6.0), offset(-1.0, 1.0);
  int near = 0;
  for (int i = 0; i < 20000; ++i) {
    const double value = std::pow(10.0, exponent(rng));
    const double x = i % 2 ? value * (1 + std::pow(10.0, -4 - (i % 12)) * offset(rng)) : std::nextafter(value, i % 4 ? 0.0 : 1e300);
    for (const char* op : {"<", "<=", ">", ">="}) {
      const std::string shown = FormatAgainst(x, "m", {Req("m", op, value)});
      const double back = std::strtod(shown.c_str(), nullptr);
      ASSERT_EQ(Compare(back, op, value), Compare(x, op, value)) << x << " " << op << " " << value << " shown as " << shown;
      ASSERT_EQ(back == value, x == value) << x << " shown as " << shown;
      near += shown.size() > 9;
    }
  }
  EXPECT_GT(near, 1000) << "the hard cases (more than four digits) were generated";
}

TEST(ReportWithUnit, TheUnitOfTheMetricTable) {
  EXPECT_EQ(WithUnit("max_position_error_m"), "max_position_error_m [m]");
  EXPECT_EQ(WithUnit("steps"), "steps [1]");
  EXPECT_EQ(WithUnit("momentum_residual"), "momentum_residual [N s, N m s]");
  EXPECT_EQ(WithUnit("no_unit_here"), "no_unit_here");
}

TEST(ReportSignalOf, EverySignalIsASeriesColumnAndEveryErrorHasOne) {
  const std::string header = "," + SeriesCsvHeader(6, 6, 3);
  int with = 0;
  for (const MetricDef& m : NumericMetrics()) {
    const std::string signal = SignalOf(m.name);
    const std::string name = m.name;
    if ((name.find("_error_") != std::string::npos || name == "momentum_residual") && name.find("rate_") != 0) {
      EXPECT_FALSE(signal.empty()) << name;
    }
    if (signal.empty()) continue;
    ++with;
    EXPECT_NE(header.find("," + signal + ","), std::string::npos) << name << " -> " << signal;
    // The signal is in the metric's unit.
    EXPECT_EQ(MetricUnit(signal), m.unit) << name << " -> " << signal;
  }
  EXPECT_EQ(with, 8 + 2);  // 6 errors, the residual, the joint-rate error, the two smallest singular values
}

TEST(ReportGroupFailures, ByOutcomeDetailAndHoldEndMostTrialsFirst) {
  const int hold = TextMetricIndex("base_hold_end");
  auto row = [&](std::int64_t trial, const std::string& outcome, const std::string& detail, const std::string& end) {
    Ledger::Row r;
    r.trial = trial, r.outcome = outcome, r.detail = detail;
    r.texts.assign(TextMetrics().size(), "");
    r.texts[hold] = end;
    return r;
  };
  const std::vector<Ledger::Row> rows = {row(0, "pass", "", "horizon"), row(1, "numerical_failure", "bad mass", "not_run"),
                                         row(2, "requirement_violated", "x < 1", "horizon"),
                                         row(3, "requirement_violated", "x < 1", "drift"),
                                         row(4, "requirement_violated", "x < 1", "horizon"),
                                         row(5, "numerical_failure", "bad mass", "not_run"),
                                         row(6, "requirement_violated", "x < 1", "horizon")};
  const std::vector<FailureGroup> g = GroupFailures(rows);
  ASSERT_EQ(g.size(), 3u);
  EXPECT_EQ(g[0].outcome, "requirement_violated");
  EXPECT_EQ(g[0].base_hold_end, "horizon");
  EXPECT_EQ(g[0].trials, (std::vector<std::int64_t>{2, 4, 6}));
  EXPECT_EQ(g[1].outcome, "numerical_failure");  // two trials, before the one that drifted
  EXPECT_EQ(g[1].trials, (std::vector<std::int64_t>{1, 5}));
  EXPECT_EQ(g[2].base_hold_end, "drift");
  EXPECT_EQ(g[2].trials, (std::vector<std::int64_t>{3}));
}

}  // namespace
}  // namespace dasr
