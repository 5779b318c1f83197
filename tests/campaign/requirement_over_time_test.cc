// Requirements over time in campaigns (issue 18): the robustness a trial computes online is the
// requirement's margin in the ledger, agrees with the scalar metric folded from the same samples, and
// decides the outcome, the statistics and the verdict; malformed ones are named with their position.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <limits>

#include "analysis/campaign_statistics.h"
#include "analysis/verdict.h"
#include "campaign/campaign.h"
#include "campaign/ledger.h"
#include "campaign/metrics.h"
#include "campaign/run_campaign.h"
#include "campaign/trial.h"
#include "common/builtin_files.h"
#include "common/input_error.h"
#include "reports/campaign_report.h"
#include "support/input_error_matcher.h"
#include "support/program.h"

namespace dasr {
namespace {

const std::string kData = std::string(DASR_SOURCE_DIR) + "/tests/data/campaigns/";

// small.toml (short_S1, 0.2 s, eight dispersions) with `requirements` and, if given, a verdict.
Campaign Small(const std::string& requirements, const std::string& more = "") {
  std::string text = ReadSource(kData + "small.toml");
  const std::string from = "requirements = [\"max_position_error_m < 2e-3\"]";
  text.replace(text.find(from), from.size(), "requirements = [" + requirements + "]\ntrials = 24" + more);
  text.erase(text.find("trials = 40\n"), 12);
  return ParseCampaign(text, kData + "small.toml");
}

// Over the same per-period samples, always[0, T] x < c is c - max x, and always[t, T] ... on the
// final sample is c - the final value: the monitor and the metrics fold the same numbers.
TEST(RequirementOverTime, IsTheMarginAndAgreesWithTheMetricsOfTheSameSamples) {
  const Campaign c = Small(
      "\"always[0, 0.2] ee_position_error_m < 2e-3\", \"always[0, t_end] base_position_error_m < 1e-6\", "
      "\"always[t_end, t_end] ee_attitude_error_deg < 0.05\", \"eventually[0, 0.2] sigma_min_JTwb > 1\"");
  ASSERT_EQ(c.requirements.size(), 4u);
  for (const Requirement& r : c.requirements) EXPECT_TRUE(r.OverTime()) << r.text;
  const std::string dir = testing::TempDir("over_time_rows").string();
  CampaignRunOptions options;
  options.out_dir = dir;
  options.threads = 2;
  options.progress = false;
  RunCampaign(c, options);
  const std::vector<Ledger::Row> rows = Ledger(dir).Rows();
  ASSERT_EQ(rows.size(), 24u);
  int violated = 0, passed = 0;
  for (const Ledger::Row& row : rows) {
    ASSERT_NE(row.outcome, "numerical_failure") << row.detail;
    const nlohmann::json margins = nlohmann::json::parse(row.margins);
    ASSERT_EQ(margins.size(), 4u);
    const auto metric = [&](const char* name) { return row.metrics[static_cast<std::size_t>(MetricIndex(name))]; };
    EXPECT_EQ(margins[0].get<double>(), 2e-3 - metric("max_position_error_m"));
    EXPECT_EQ(margins[1].get<double>(), 1e-6 - metric("max_base_position_error_m"));
    EXPECT_EQ(margins[2].get<double>(), 0.05 - metric("final_attitude_error_deg"));
    // sigma_min(J_Tw^b) is exact every period when a monitor reads it (not the planner's lower bound,
    // which it reports where the bound cannot lower the minimum): its largest is the series' largest.
    if (row.trial < 3) {
      const TrialRecord with_series = RunTrial(c, row.trial, /*record_series=*/true);
      double largest = 0.0;
      for (const SeriesRow& r : with_series.series) largest = std::max(largest, r.sigma_min_JTwb);
      EXPECT_EQ(margins[3].get<double>(), largest - 1.0) << row.trial;
    }
    bool all = true;
    for (std::size_t k = 0; k < 4; ++k) {
      const bool met = margins[k].get<double>() > 0.0;
      all = all && met;
      EXPECT_EQ(row.detail.find(c.requirements[k].text) == std::string::npos, met) << row.detail;
    }
    EXPECT_EQ(row.outcome, all ? "pass" : "requirement_violated");
    (all ? passed : violated) += 1;
    EXPECT_EQ(Ledger::MarginsOf(c, row), margins.get<std::vector<double>>());
  }
  EXPECT_GT(violated, 0);  // the thresholds split the trials
  EXPECT_GT(passed, 0);
  const analysis::CampaignStatistics s = analysis::ComputeCampaignStatistics(c, rows, 0.9);
  for (std::size_t k = 0; k < 4; ++k) {
    std::int64_t met = 0;
    for (const Ledger::Row& row : rows) met += nlohmann::json::parse(row.margins)[k].get<double>() > 0.0 ? 1 : 0;
    EXPECT_EQ(s.requirements[k].met, met) << c.requirements[k].text;
  }
}

// The report of a campaign whose first requirement is over time, violated by some trials: its tables
// name it with its lowest robustness, and nothing reads a metric column it does not have (the
// sanitizer build runs this too).
TEST(RequirementOverTime, TheReportShowsARequirementOverTimeFirst) {
  const Campaign c = Small("\"always[0.1, 0.2] ee_position_error_m < 2e-3\", \"max_position_error_m < 2e-3\"");
  const std::string dir = testing::TempDir("over_time_report").string();
  CampaignRunOptions options;
  options.out_dir = dir;
  options.threads = 2;
  options.progress = false;
  const CampaignSummary run = RunCampaign(c, options);
  ASSERT_GT(run.violated, 0);
  const ReportSummary report = WriteCampaignReport(dir, ReportOptions{});
  const std::string md = testing::ReadAll(report.markdown);
  EXPECT_NE(md.find("| always\\[0.1, 0.2\\] ee\\_position\\_error\\_m \\< 2e-3 | "), std::string::npos) << md;
  EXPECT_NE(md.find("robustness -"), std::string::npos) << md;  // the violated table: its worst robustness
}

// The trial is a function of u: the same point gives the same robustness, bit for bit.
TEST(RequirementOverTime, RepeatsBitForBitAndIsJudgedByTheVerdict) {
  const Campaign c = Small("\"always[0.05, 0.2] (ee_position_error_m < 1e-3 -> eventually[0, 0.02] joint_rate_rad_s < 1)\"",
                           "\n[verdict]\nrequirement = \"always[0.05, 0.2] (ee_position_error_m < 1e-3 -> eventually[0, "
                           "0.02] joint_rate_rad_s < 1)\"\nat_least = 0.5\n");
  const TrialRecord a = RunTrial(c, 3, false), b = RunTrial(c, 3, true);
  ASSERT_EQ(a.margins.size(), 1u);
  EXPECT_EQ(a.margins, b.margins);  // with and without the series
  EXPECT_TRUE(std::isfinite(a.margins[0]));
  ASSERT_EQ(c.verdict.size(), 1u);
  EXPECT_EQ(c.verdict[0].index, 0);
  Ledger::Row row = Ledger::RowOf(a);
  EXPECT_EQ(analysis::Meets(c, c.verdict[0], row), a.margins[0] > 0.0);
  row.margins = "[-1.5]";
  EXPECT_FALSE(analysis::Meets(c, c.verdict[0], row));
  row.margins = "[0.25]";
  EXPECT_EQ(analysis::Meets(c, c.verdict[0], row), row.outcome != "numerical_failure");
}

// An anchor moves with its dispersed event: over S2 with the pulse's start drawn from [2, 9] s, the
// robustness of "always[t_pulse + 3, t_pulse + 8] x < c" is c minus the largest x of the trial's
// series inside its own window, found from the series and the trial's as-applied start.
TEST(RequirementOverTime, AnAnchorMovesWithItsDispersedEvent) {
  const std::string text =
      "name = \"anchored\"\nscenario = \"scenarios/S2.toml\"\ntrials = 3\nseed = 5\n"
      "requirements = [\"always[t_pulse + 3, t_pulse + 8] base_position_error_m < 1e-4\", "
      "\"eventually[t_pulse + 6, t_end] sigma_min_JTwb > 0\"]\n"
      "[[dispersions]]\nparameter = \"disturbances[0].start_s\"\ndistribution = \"uniform\"\nmode = \"set\"\nlow = 2.0\n"
      "high = 9.0\nunit = \"s\"\n[retention]\nfailures = false\n";
  const Campaign c = ParseCampaign(text, "builtin:campaigns/anchored.toml");
  for (std::int64_t i = 0; i < 3; ++i) {
    const TrialRecord r = RunTrial(c, i, /*record_series=*/true);
    const double start = nlohmann::json::parse(r.inputs_json)["disturbances[0].start_s"].get<double>();
    const double h = c.base.control_period, a = start + 3.0, b = start + 8.0;
    double largest = 0.0, largest_sigma = 0.0;
    int samples = 0;
    for (const SeriesRow& row : r.series) {
      if (row.t >= start + 6.0 - 1e-9 * h) largest_sigma = std::max(largest_sigma, row.sigma_min_JTwb);
      if (row.t < a - 1e-9 * h || row.t > b + 1e-9 * h) continue;
      largest = std::max(largest, row.base_position_error.norm());
      ++samples;
    }
    EXPECT_GT(samples, 4990) << "start " << start;
    EXPECT_EQ(r.margins.at(0), 1e-4 - largest) << "start " << start;
    // A monitor reading sigma_min(J_Tw^b) sees the value the series records, the exact one every period.
    // (The planner's lower bound, which it reports where the bound cannot lower the run's minimum, is
    // not taken in these runs either way: the check holds with and without the monitor's demand.)
    const TrialRecord without_series = RunTrial(c, i, /*record_series=*/false);
    EXPECT_EQ(without_series.margins.at(1), largest_sigma) << "start " << start;
  }
}

TEST(RequirementOverTime, MalformedOnesNameTheFileTheRequirementAndThePosition) {
  const std::string path = kData + "small.toml";
  const auto expect = [&](const std::string& requirement, const std::vector<std::string>& expected, const std::string& more = "") {
    testing::ExpectInputError([&] { Small("\"" + requirement + "\"", more); }, requirement, path, expected);
  };
  expect("always[0, 2] ee_position_eror_m < 1",
         {"requirements", "always[0, 2] ee_position_eror_m < 1", "at position 14", "no signal 'ee_position_eror_m'",
          "known: ee_position_error_m, ee_attitude_error_deg"});
  expect("always[0, 2 ee_position_error_m < 1", {"requirements", "at position 13", "expected ']'"});
  expect("always[t_pulse, t_pulse + 1] ee_position_error_m < 1", {"requirements", "t_pulse", "no [[disturbances]]"});
  expect("max_position_eror_m < 1", {"no metric 'max_position_eror_m'", "known: max_position_error_m", "on a signal: ee_position_error_m"});
  expect("always[0, 0.1] ee_position_error_m < 1", {"verdict", "requirement", "must be one of the campaign's requirements"},
         "\n[verdict]\nrequirement = \"always[0, 0.2] ee_position_error_m < 1\"\nat_least = 0.5\n");
}

}  // namespace
}  // namespace dasr
