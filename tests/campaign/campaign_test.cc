// The campaign engine: loading and binding, thread-count independence, resumption, failures.
#include "campaign/run_campaign.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <fstream>

#include "campaign/campaign.h"
#include "campaign/ledger.h"
#include "campaign/metrics.h"
#include "campaign/trial.h"
#include "common/builtin_files.h"
#include "common/input_error.h"
#include "scenario/series_csv.h"
#include "support/input_error_matcher.h"
#include "support/program.h"

namespace dasr {
namespace {

const std::string kData = std::string(DASR_SOURCE_DIR) + "/tests/data/campaigns/";

std::string FreshDir(const std::string& name) { return testing::TempDir("campaign_" + name).string(); }

CampaignSummary RunInto(const Campaign& c, const std::string& dir, int threads) {
  CampaignRunOptions options;
  options.out_dir = dir;
  options.threads = threads;
  options.progress = false;
  return RunCampaign(c, options);
}

TEST(Campaign, ShippedCampaignsLoadAndBind) {
  for (const char* name : {"default", "paper_singularity", "paper_disturbance", "model_mismatch", "singular_crossings",
                           "actuator_lag", "sensor_noise"}) {
    const Campaign c = LoadCampaign(name);
    EXPECT_EQ(c.name, name);
    EXPECT_GT(c.trials, 0);
    EXPECT_FALSE(c.dispersions.empty()) << name;
    EXPECT_FALSE(c.requirements.empty()) << name;
  }
}

TEST(Campaign, LoadsFromProvidedTextsAloneAsAnMpiRankDoes) {
  // What one process read from disk, handed to another: no file at those paths needed.
  const std::string small = std::string(DASR_SOURCE_DIR) + "/tests/data/campaigns/small.toml";
  const Campaign original = LoadCampaign(small);
  const std::map<std::string, std::string> read = SourcesRead();
  ASSERT_TRUE(read.count(small));
  const std::string scenario = std::string(DASR_SOURCE_DIR) + "/tests/data/short_S1.toml";
  ASSERT_TRUE(read.count(scenario));
  const std::string robot = std::string(DASR_SOURCE_DIR) + "/campaigns/robots/paper.toml";  // the scenario's robot file
  ASSERT_TRUE(read.count(robot));
  ProvideSources({{"/nonexistent/dir/small.toml", read.at(small)},
                  {"/nonexistent/short_S1.toml", read.at(scenario)},
                  {"/campaigns/robots/paper.toml", read.at(robot)}});
  const Campaign elsewhere = LoadCampaign("/nonexistent/dir/small.toml");
  EXPECT_EQ(elsewhere.hash, original.hash);
  EXPECT_EQ(RunTrial(elsewhere, 3, false).inputs_json, RunTrial(original, 3, false).inputs_json);
  EXPECT_THROW(LoadCampaign("/nonexistent/dir/other.toml"), InputError);
}

TEST(Campaign, OneAndTwoThreadsGiveIdenticalRows) {
  const Campaign c = LoadCampaign(kData + "small.toml");
  const std::string a = FreshDir("threads1"), b = FreshDir("threads2");
  const CampaignSummary one = RunInto(c, a, 1), two = RunInto(c, b, 2);
  EXPECT_EQ(one.recorded, c.trials);
  EXPECT_EQ(two.recorded, c.trials);
  EXPECT_GT(one.passed, 0);
  EXPECT_GT(one.violated, 0);  // the requirement splits the trials
  EXPECT_EQ(Ledger(a).ExportCsv(), Ledger(b).ExportCsv());
}

TEST(Campaign, ATrialIsAPureFunctionOfItsIndex) {
  const Campaign c = LoadCampaign(kData + "small.toml");
  const TrialRecord first = RunTrial(c, 5, false), again = RunTrial(c, 5, false);
  EXPECT_EQ(first.inputs_json, again.inputs_json);
  EXPECT_EQ(first.metrics.max_position_error_m, again.metrics.max_position_error_m);
  EXPECT_NE(first.inputs_json, RunTrial(c, 6, false).inputs_json);
  // Sampling and evaluation are separate: the same values through EvaluateTrial give the same row.
  const TrialRecord direct = EvaluateTrial(c.base, SampleTrial(c, 5), c.requirements, RunOptions{});
  EXPECT_EQ(direct.metrics.max_position_error_m, first.metrics.max_position_error_m);
  EXPECT_EQ(direct.outcome, first.outcome);
}

TEST(Campaign, ResumingAPartialLedgerGivesTheRowsOfAnUninterruptedRun) {
  const Campaign c = LoadCampaign(kData + "small.toml");
  const std::string whole = FreshDir("whole"), part = FreshDir("part");
  RunInto(c, whole, 2);
  {  // a ledger that holds only some trials, as a killed run leaves it (the CLI test kills for real)
    CampaignRunOptions options;
    options.out_dir = part;
    options.progress = false;
    options.shard_index = 0;
    options.shard_count = 3;
    RunCampaign(c, options);
  }
  EXPECT_LT(Ledger(part).DoneTrials().size(), static_cast<std::size_t>(c.trials));
  const CampaignSummary resumed = RunInto(c, part, 2);
  EXPECT_EQ(resumed.recorded, c.trials);
  EXPECT_EQ(Ledger(part).ExportCsv(), Ledger(whole).ExportCsv());
  EXPECT_EQ(RunInto(c, part, 2).ran, 0);  // a finished campaign: nothing to do
}

TEST(Campaign, AChangedCampaignIsRefusedUnlessFresh) {
  const Campaign c = LoadCampaign(kData + "small.toml");
  const std::string dir = FreshDir("changed");
  RunInto(c, dir, 2);
  std::string text = c.text;
  text.replace(text.find("seed = 7"), 8, "seed = 8");
  const Campaign changed = ParseCampaign(text, c.source);
  testing::ExpectInputError([&] { RunInto(changed, dir, 2); }, "changed", dir, {"holds another campaign", "--fresh"});
  CampaignRunOptions options;
  options.out_dir = dir;
  options.fresh = true;
  options.progress = false;
  EXPECT_EQ(RunCampaign(changed, options).ran, changed.trials);
}

TEST(Campaign, NumericalFailuresAreRecordedAndTheCampaignCompletes) {
  const Campaign c = LoadCampaign(kData + "failing.toml");
  const std::string dir = FreshDir("failing");
  const CampaignSummary s = RunInto(c, dir, 2);
  EXPECT_EQ(s.recorded, c.trials);
  EXPECT_GT(s.failed, 0);
  EXPECT_GT(s.passed, 0);
  const std::string csv = Ledger(dir).ExportCsv();
  EXPECT_NE(csv.find("numerical_failure,\"sampled robot is not physical: robot: base mass"), std::string::npos) << csv;
  EXPECT_EQ(s.series_kept, s.failed);  // failures keep their time series
}

// The metric table reaches the ledger: its columns (read back through SQL by ExportCsv), the
// requirement parser and the retained series' columns.
TEST(Campaign, EveryTableMetricIsALedgerColumnARequirementAndTheSeriesHasItsNewColumns) {
  const Campaign c = LoadCampaign(kData + "small.toml");
  const std::string dir = FreshDir("metric_columns");
  RunInto(c, dir, 2);
  const Ledger ledger(dir);
  const std::string csv = ledger.ExportCsv();
  std::string header = "trial,outcome,detail,inputs";
  for (const MetricDef& m : NumericMetrics()) header += std::string(",") + m.name;
  EXPECT_EQ(csv.substr(0, csv.find('\n')), header + ",base_hold_end");
  for (const MetricDef& m : NumericMetrics()) {
    std::string text = testing::TestCampaignText("small");
    const std::string requirement = "max_position_error_m < 2e-3";
    text.replace(text.find(requirement), requirement.size(), std::string(m.name) + " >= 0");
    const Campaign parsed = ParseCampaign(text, "metric_requirement.toml");
    ASSERT_EQ(parsed.requirements.size(), 1u);
    EXPECT_EQ(parsed.requirements[0].column, MetricIndex(m.name)) << m.name;
  }
  const std::vector<std::int64_t> kept = ledger.SeriesTrials();
  ASSERT_FALSE(kept.empty());
  bool ran = false;
  for (const std::int64_t trial : kept) {
    const SeriesTable series = ParseSeriesCsv(ledger.Series(trial));
    ran = ran || !series.rows.empty();
    for (const char* column : {"sigma_min_Jm_lower_bound", "sigma_min_JTwb", "theta_b3_rad", "theta_dot_a6_rad_s", "wheel_speed1_rad_s",
                               "F_hat_P1_Ns", "F_hat_L3_Nms"}) {
      EXPECT_NO_THROW(series.Column(column)) << column;
    }
  }
  EXPECT_TRUE(ran);
}

TEST(Campaign, EarlyStopIsTheSameForAnyThreadCountAndIsRecorded) {
  const Campaign c = LoadCampaign(kData + "early_stop.toml");
  const std::string a = FreshDir("early1"), b = FreshDir("early2");
  const CampaignSummary one = RunInto(c, a, 1), two = RunInto(c, b, 2);
  // 0 failures in n trials proves "met in >= 90% at 90% confidence" once 0.1^(1/n) >= 0.9: n >= 22,
  // checked every 5 trials: it stops at 25.
  EXPECT_EQ(one.recorded, 25);
  EXPECT_EQ(two.recorded, 25);
  EXPECT_EQ(Ledger(a).ExportCsv(), Ledger(b).ExportCsv());
  EXPECT_EQ(Ledger(a).Manifest("stopped_at"), "25");
  EXPECT_NE(Ledger(a).Manifest("stop_reason").find("proved after 25 trials"), std::string::npos);
  EXPECT_EQ(RunInto(c, a, 2).ran, 0);  // a stopped campaign stays stopped
}

using testing::MalformedCase;
class BadCampaignTest : public ::testing::TestWithParam<MalformedCase> {};

TEST_P(BadCampaignTest, IsRejectedNamingTheKey) {
  const MalformedCase& c = GetParam();
  const std::string text = testing::EditOnce(ReadSource(kData + "small.toml"), c);
  const std::string path = kData + "bad_" + c.name + ".toml.tmp";  // beside small.toml: its scenario path resolves
  testing::ExpectFileRejected(path, text, [](const std::string& p) { LoadCampaign(p); }, c);
}

INSTANTIATE_TEST_SUITE_P(
    Malformed, BadCampaignTest,
    ::testing::Values(
        MalformedCase{"unknown_key", "seed = 7", "seed = 7\ncolour = 1", {"colour", "unknown key"}},
        MalformedCase{"wrong_type", "trials = 40", "trials = \"many\"", {"trials", "expected an integer", "many"}},
        MalformedCase{"negative_trials", "trials = 40", "trials = -5", {"trials", "positive", "-5"}},
        MalformedCase{"unbound_parameter", "parameter = \"robot.base.mass_kg\"", "parameter = \"robot.base.colour_kg\"",
                    {"dispersions[0].parameter", "binds to nothing", "robot.base.colour_kg"}},
        MalformedCase{"bad_sigma", "sigma = 5.0", "sigma = -5.0", {"dispersions[0].sigma", "> 0", "-5.0"}},
        MalformedCase{"bad_bounds", "low = -20.0\nhigh = 20.0", "low = 20.0\nhigh = -20.0", {"dispersions[3].high", "exceed low"}},
        MalformedCase{"bad_unit", "sigma = 1.0\nunit = \"deg\"", "sigma = 1.0\nunit = \"kg\"", {"dispersions[7].unit", "not a unit of angle"}},
        MalformedCase{"bad_distribution", "parameter = \"robot.base.mass_kg\"\ndistribution = \"normal\"",
                      "parameter = \"robot.base.mass_kg\"\ndistribution = \"gaussian\"",
                    {"dispersions[0].distribution", "expected one of", "gaussian"}},
        MalformedCase{"bad_requirement", "max_position_error_m < 2e-3", "max_position_error < 2e-3",
                    {"requirements", "no metric 'max_position_error'"}},
        MalformedCase{"missing_scenario", "scenario = \"../short_S1.toml\"", "scenario = \"../nothing.toml\"",
                    {"nothing.toml", "cannot open"}}),
    [](const ::testing::TestParamInfo<MalformedCase>& info) { return info.param.name; });

}  // namespace
}  // namespace dasr
