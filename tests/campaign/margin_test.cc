// Requirement margins (issue 17): g > 0 exactly where the requirement holds, decades above a positive
// threshold, the lowest for a trial that did not finish, stored in every ledger row, and added to a
// ledger written before they were.
#include <gtest/gtest.h>

#include <SQLiteCpp/SQLiteCpp.h>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <random>

#include "analysis/campaign_statistics.h"
#include "campaign/campaign.h"
#include "campaign/ledger.h"
#include "campaign/run_campaign.h"
#include "campaign/trial.h"
#include "common/builtin_files.h"
#include "support/program.h"

namespace dasr {
namespace {

const std::string kData = std::string(DASR_SOURCE_DIR) + "/tests/data/campaigns/";
constexpr double kInf = std::numeric_limits<double>::infinity();

Requirement Threshold(const std::string& op, double value) {
  Requirement r;
  r.metric = "x";
  r.op = op;
  r.value = value;
  return r;
}

CampaignSummary RunInto(const Campaign& c, const std::string& dir) {
  CampaignRunOptions options;
  options.out_dir = dir;
  options.threads = 2;
  options.progress = false;
  return RunCampaign(c, options);
}

TEST(Margin, IsPositiveExactlyWhereTheRequirementHoldsAndZeroAtTheThreshold) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> exponent(-14.0, 4.0), unit(-1.0, 1.0);
  for (const char* op : {"<", "<=", ">", ">="}) {
    for (const double c : {1e-6, 2.5, 0.0, -3.0}) {
      const Requirement r = Threshold(op, c);
      EXPECT_EQ(r.Margin(c), 0.0) << op << " " << c;
      for (int i = 0; i < 3000; ++i) {
        double x = std::copysign(std::pow(10.0, exponent(rng)), unit(rng));
        if (i % 3 == 0) x = c + std::abs(c + 1.0) * 1e-12 * unit(rng);  // next to the threshold
        if (i % 97 == 0) x = 0.0;
        if (x == c) continue;
        EXPECT_EQ(r.Margin(x) > 0.0, r.Holds(x)) << "x " << op << " " << c << " at x = " << x << ": " << r.Margin(x);
      }
    }
  }
}

TEST(Margin, CountsDecadesAboveAPositiveThresholdAndTheMetricsUnitAtOrBelowZero) {
  EXPECT_NEAR(Threshold("<", 1e-6).Margin(1e-8), 2.0, 1e-15);
  EXPECT_NEAR(Threshold("<", 1e-6).Margin(1e-3), -3.0, 1e-15);
  EXPECT_NEAR(Threshold(">", 0.05).Margin(0.5), 1.0, 1e-15);
  EXPECT_NEAR(Threshold(">=", 0.05).Margin(5e-4), -2.0, 1e-15);
  // A metric of exactly 0: the smallest normal double, about 302 decades inside "< 1e-6".
  EXPECT_NEAR(Threshold("<", 1e-6).Margin(0.0), std::log10(1e-6 / std::numeric_limits<double>::min()), 1e-12);
  EXPECT_GT(Threshold("<", 1e-6).Margin(0.0), 300.0);
  EXPECT_LT(Threshold(">", 1e-6).Margin(0.0), -300.0);
  EXPECT_EQ(Threshold("<", 0.0).Margin(-2.0), 2.0);
  EXPECT_EQ(Threshold(">", -1.0).Margin(3.0), 4.0);
  EXPECT_EQ(Threshold("<", 1e-6).Margin(std::nan("")), -kInf);
  EXPECT_EQ(Threshold("<", 1e-6).Margin(kInf), -kInf);
}

// Rows of a campaign where half the trials sample a negative base mass (numerical failures): each row
// has one margin per requirement, null (the lowest) where the trial did not finish, and otherwise
// positive exactly where its stored metric meets the requirement.
TEST(Margin, EveryRowStoresItsMarginsAndATrialThatDidNotFinishHasTheLowest) {
  std::string text = ReadSource(kData + "failing.toml");
  const std::string seed = "seed = 11\n";
  text.replace(text.find(seed), seed.size(),
               seed + "requirements = [\"max_position_error_m < 2e-3\", \"final_position_error_m < 1e-12\"]\n");
  const Campaign c = ParseCampaign(text, kData + "failing.toml");
  ASSERT_EQ(c.requirements.size(), 2u);
  const std::string dir = testing::TempDir("margin_rows").string();
  RunInto(c, dir);
  const std::vector<Ledger::Row> rows = Ledger(dir).Rows();
  ASSERT_EQ(static_cast<std::int64_t>(rows.size()), c.trials);
  int failed = 0, finished = 0;
  std::int64_t first_failed = -1;
  for (const Ledger::Row& row : rows) {
    const nlohmann::json margins = nlohmann::json::parse(row.margins);
    ASSERT_EQ(margins.size(), 2u) << row.margins;
    if (row.outcome == "numerical_failure") {
      ++failed;
      if (first_failed < 0) first_failed = row.trial;
      for (const auto& g : margins) EXPECT_TRUE(g.is_null()) << row.margins;
      continue;
    }
    ++finished;
    bool all = true;
    for (std::size_t k = 0; k < 2; ++k) {
      const Requirement& r = c.requirements[k];
      const bool holds = r.Holds(row.metrics[r.column]);
      all = all && holds;
      ASSERT_TRUE(margins[k].is_number()) << row.margins;
      EXPECT_EQ(margins[k].get<double>() > 0.0, holds) << r.text << ": " << row.margins;
      EXPECT_EQ(margins[k].get<double>(), r.Margin(row.metrics[r.column]));  // the text reads back to the double
    }
    EXPECT_EQ(row.outcome, all ? "pass" : "requirement_violated");
  }
  EXPECT_GT(failed, 0);
  EXPECT_GT(finished, 0);
  // dasr stats' lowest margin: minus infinity at the first trial that did not finish.
  const analysis::CampaignStatistics s = analysis::ComputeCampaignStatistics(c, rows, 0.9);
  ASSERT_EQ(s.requirements.size(), 2u);
  for (const analysis::RequirementVerdict& v : s.requirements) {
    EXPECT_EQ(v.lowest_margin, -kInf) << v.text;
    EXPECT_EQ(v.lowest_margin_trial, first_failed) << v.text;
  }
}

TEST(Margin, ALedgerWrittenBeforeMarginsWereStoredGetsThemFromItsRowsWhenItIsResumed) {
  const Campaign c = LoadCampaign(kData + "small.toml");
  const std::string dir = testing::TempDir("margin_backfill").string();
  RunInto(c, dir);
  const std::string before = Ledger(dir).ExportCsv();
  {  // what an earlier dasr wrote: no margins column
    SQLite::Database db(dir + "/campaign.sqlite", SQLite::OPEN_READWRITE);
    db.exec("ALTER TABLE trials DROP COLUMN margins");
  }
  for (const Ledger::Row& row : Ledger(dir).Rows()) EXPECT_EQ(row.margins, "");  // a reader leaves it alone
  EXPECT_EQ(RunInto(c, dir).ran, 0);  // the writer adds the column; nothing to run
  EXPECT_EQ(Ledger(dir).ExportCsv(), before);
}

}  // namespace
}  // namespace dasr
