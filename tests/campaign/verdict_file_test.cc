// A campaign's [verdict]: parsed from the file ([verdict] or [[verdict]]), and judged over rows
// whose counts are known, against the closed forms of the Clopper-Pearson bounds.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "analysis/statistics.h"
#include "analysis/verdict.h"
#include "campaign/campaign.h"
#include "campaign/metrics.h"
#include "common/builtin_files.h"
#include "support/input_error_matcher.h"

namespace dasr {
namespace {

const std::string kSource = std::string(DASR_SOURCE_DIR) + "/tests/data/campaigns/verdict.toml";

// tests/data/campaigns/verdict.toml with its [[verdict]] tables replaced by `verdict`.
Campaign WithVerdict(const std::string& verdict) {
  std::string text = ReadSource(kSource);
  text = text.substr(0, text.find("[[verdict]]")) + verdict;
  return ParseCampaign(text, kSource);
}

TEST(VerdictFile, OneTableOrAnArrayOfThemWithTheirDefaults) {
  const Campaign one = WithVerdict("[verdict]\nat_least = 0.99\n");
  ASSERT_EQ(one.verdict.size(), 1u);
  EXPECT_EQ(one.verdict[0].text, "all");  // no requirement: the whole trial
  EXPECT_FALSE(one.verdict[0].requirement.has_value());
  EXPECT_EQ(one.verdict[0].at_least, 0.99);
  EXPECT_EQ(one.verdict[0].confidence, 0.9);

  const Campaign two = LoadCampaign(kSource);
  ASSERT_EQ(two.verdict.size(), 2u);
  EXPECT_FALSE(two.verdict[0].requirement.has_value());
  ASSERT_TRUE(two.verdict[1].requirement.has_value());
  EXPECT_EQ(two.verdict[1].text, "momentum_residual < 1e-9");
  EXPECT_EQ(two.verdict[1].requirement->column, MetricIndex("momentum_residual"));
  EXPECT_EQ(two.verdict[1].requirement->value, 1e-9);

  // A requirement need not be one of `requirements`; "all" may be written.
  const Campaign other = WithVerdict("[[verdict]]\nrequirement = \"all\"\nat_least = 0.5\nconfidence = 0.75\n"
                                     "[[verdict]]\nrequirement = \"max_position_error_m <= 2e-3\"\nat_least = 0.8\n");
  ASSERT_EQ(other.verdict.size(), 2u);
  EXPECT_FALSE(other.verdict[0].requirement.has_value());
  EXPECT_EQ(other.verdict[0].confidence, 0.75);
  EXPECT_EQ(other.verdict[1].requirement->op, "<=");

  EXPECT_TRUE(LoadCampaign("default").verdict.empty());
  const Campaign quick = LoadCampaign("ci_quick");  // what dasr check runs
  ASSERT_EQ(quick.verdict.size(), 2u);
  EXPECT_GE(quick.trials, analysis::TrialsNeeded(quick.verdict[0].at_least, quick.verdict[0].confidence));
}

TEST(VerdictFile, BadValuesNameTheFileTheKeyAndTheValue) {
  testing::ExpectInputError([] { WithVerdict("[verdict]\nat_least = 1\n"); }, "at_least_1", kSource,
                            {"verdict.at_least", "must be below 1", "(got 1)"});
  testing::ExpectInputError([] { WithVerdict("[verdict]\nat_least = 0.9\nconfidence = -0.5\n"); }, "negative_confidence", kSource,
                            {"verdict.confidence", "must be > 0", "(got -0.5)"});
  testing::ExpectInputError([] { WithVerdict("[verdict]\nat_least = \"most\"\n"); }, "string_at_least", kSource,
                            {"verdict.at_least", "most"});
  const std::string top_level = "verdict = 3\n" + ReadSource(kSource).substr(0, ReadSource(kSource).find("[[verdict]]"));
  testing::ExpectInputError([&] { ParseCampaign(top_level, kSource); }, "not_a_table", kSource,
                            {":1: verdict: expected an array of tables ([[verdict]])", "(got 3)"});
}

// A row of known outcome whose momentum residual is `residual`.
Ledger::Row Row(const std::string& outcome, double residual) {
  Ledger::Row r;
  r.outcome = outcome;
  r.metrics.assign(NumericMetrics().size(), std::numeric_limits<double>::quiet_NaN());
  r.metrics[MetricIndex("momentum_residual")] = residual;
  return r;
}

TEST(VerdictFile, JudgedOverRowsAgainstTheClosedForms) {
  const Campaign c = LoadCampaign(kSource);  // all, and momentum_residual < 1e-9, each >= 90% at 90%
  std::vector<Ledger::Row> rows(30, Row("pass", 1e-12));
  std::vector<analysis::CriterionVerdict> v = analysis::JudgeVerdict(c, rows);
  ASSERT_EQ(v.size(), 2u);
  for (const analysis::CriterionVerdict& x : v) {
    EXPECT_EQ(x.outcome, analysis::VerdictOutcome::kProved) << x.Brief();
    EXPECT_EQ(x.met, 30);
    EXPECT_NEAR(x.lower, std::pow(0.1, 1.0 / 30), 1e-12);  // (1 - c)^(1/n) with no failure
  }
  EXPECT_EQ(analysis::VerdictExitCode(v), 0);

  // A trial that did not finish meets no requirement, whatever its metrics; a violated one still
  // meets the requirements it held.
  rows[0] = Row("numerical_failure", 1e-12);
  rows[1] = Row("requirement_violated", 1e-12);
  v = analysis::JudgeVerdict(c, rows);
  EXPECT_EQ(v[0].met, 28);
  EXPECT_EQ(v[1].met, 29);

  // None of 10: refuted, the upper bound 1 - 0.1^(1/10) = 20.57%.
  v = analysis::JudgeVerdict(c, std::vector<Ledger::Row>(10, Row("timed_out", 1.0)));
  EXPECT_EQ(v[0].outcome, analysis::VerdictOutcome::kRefuted);
  EXPECT_NEAR(v[0].upper, 1 - std::pow(0.1, 0.1), 1e-12);
  EXPECT_NE(v[0].Brief().find("REFUTED — 0/10 passed, upper bound 20.57% < 90%"), std::string::npos) << v[0].Brief();
  EXPECT_EQ(analysis::VerdictExitCode(v), 1);

  // 10 of 10: neither (lower 79.43%, upper 100%); 22 failure-free trials prove 90% at 90%: 12 more.
  v = analysis::JudgeVerdict(c, std::vector<Ledger::Row>(10, Row("pass", 0.0)));
  EXPECT_EQ(v[0].outcome, analysis::VerdictOutcome::kNotProved);
  EXPECT_EQ(v[0].more_needed, analysis::TrialsNeeded(0.9, 0.9) - 10);
  EXPECT_EQ(v[0].more_needed, 12);
  EXPECT_NE(v[0].Brief().find("NOT PROVED — 10/10 passed, lower bound 79.43% < 90% (upper bound 100.00%): needs 12 more passing "
                              "trials"),
            std::string::npos) << v[0].Brief();
  EXPECT_NE(v[1].Brief().find("needs 12 more trials that meet it"), std::string::npos) << v[1].Brief();
  EXPECT_EQ(analysis::VerdictExitCode(v), 1);
  EXPECT_EQ(analysis::VerdictExitCode({}), 0);  // no [verdict]: today's exit code
}

// After an early stop the campaign's n was chosen by looking at the trials: the verdict's bounds are
// the anytime-valid ones. With no failure, 34 trials prove 90% at 90% (the mixture evidence
// (1 - 0.9^(n+1)) / ((n + 1) 0.9^n 0.1) reaches 10, analysis/sequential.h) where 22 would at a fixed n.
TEST(VerdictFile, AfterAnEarlyStopTheBoundsAreAnytimeValid) {
  Campaign c = LoadCampaign(kSource);
  c.early_stop.enabled = true;
  std::vector<analysis::CriterionVerdict> v = analysis::JudgeVerdict(c, std::vector<Ledger::Row>(30, Row("pass", 0.0)));
  EXPECT_TRUE(v[0].anytime);
  EXPECT_EQ(v[0].outcome, analysis::VerdictOutcome::kNotProved);  // a fixed-n bound would prove it at 30
  EXPECT_LT(v[0].lower, std::pow(0.1, 1.0 / 30));
  EXPECT_EQ(v[0].more_needed, 4);
  EXPECT_NE(v[0].Brief().find("anytime-valid lower bound"), std::string::npos) << v[0].Brief();
  v = analysis::JudgeVerdict(c, std::vector<Ledger::Row>(34, Row("pass", 0.0)));
  EXPECT_EQ(v[0].outcome, analysis::VerdictOutcome::kProved) << v[0].Brief();
}

// A bound that rounds to the threshold is printed with the digits that tell them apart.
TEST(VerdictFile, ABoundBesideTheThresholdIsNotPrintedAsEqualToIt) {
  analysis::CriterionVerdict v;
  v.name = "x";
  v.at_least = 0.9;
  v.lower = 0.89999;
  v.upper = 1.0;
  v.outcome = analysis::VerdictOutcome::kNotProved;
  EXPECT_NE(v.Brief().find("lower bound 89.999% < 90%"), std::string::npos) << v.Brief();
}

}  // namespace
}  // namespace dasr
