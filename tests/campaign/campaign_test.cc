// The campaign engine: loading and binding, thread-count independence, resumption, failures.
#include "campaign/run_campaign.h"

#include <gtest/gtest.h>

#include <SQLiteCpp/SQLiteCpp.h>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <map>
#include <set>
#include <fstream>

#include "analysis/early_stop.h"
#include "campaign/campaign.h"
#include "campaign/ledger.h"
#include "campaign/metrics.h"
#include "campaign/sampling_design.h"
#include "campaign/trial.h"
#include "campaign/trial_pipeline.h"
#include "common/builtin_files.h"
#include "common/input_error.h"
#include "scenario/scenario_file.h"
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
  options.stop_rule = analysis::MakeEarlyStopRule;
  return RunCampaign(c, options);
}

TEST(Campaign, ShippedCampaignsLoadAndBind) {
  for (const char* name : {"default", "paper_singularity", "paper_disturbance", "model_mismatch", "singular_crossings",
                           "actuator_lag", "sensor_noise", "servo_limits", "servo_limits_S1"}) {
    const Campaign c = LoadCampaign(name);
    EXPECT_EQ(c.name, name);
    EXPECT_GT(c.trials, 0);
    EXPECT_GT(c.inputs.dimension(), 0) << name;
    EXPECT_FALSE(c.requirements.empty()) << name;
  }
}

TEST(Campaign, APlantTableRunsItsScenarioOnTheDynamicPlant) {
  // servo_limits_S1 names scenarios/S1.toml (kinematic) and sets model = "dynamic" in its [plant].
  const Campaign c = LoadCampaign("servo_limits_S1");
  EXPECT_EQ(LoadScenario("S1").plant.model, PlantModel::kKinematic);
  EXPECT_EQ(c.base.plant.model, PlantModel::kDynamic);
  EXPECT_EQ(c.base.plant.servo.integrator, Integrator::kImplicit);
  const TrialRecord t = RunTrial(c, 0, false);
  ASSERT_NE(t.outcome, TrialOutcome::kNumericalFailure) << t.detail;
  // The servos lag their set points (the kinematic plant's rates meet them exactly), and the row
  // records the dispersed servo inputs.
  EXPECT_GT(t.metrics.max_joint_rate_error_rad_s, 1e-6);
  EXPECT_NE(t.inputs_json.find("plant.joint_torque_limit_Nm"), std::string::npos);
  EXPECT_EQ(RunTrial(c, 0, false).metrics.max_position_error_m, t.metrics.max_position_error_m);  // bit for bit
}

TEST(Campaign, ARobotMujocoRefusesIsANumericalFailureOfItsTrial) {
  const Campaign c = LoadCampaign(kData + "dynamic_heavy_wheel.toml");
  const TrialRecord t = RunTrial(c, 0, false);
  EXPECT_EQ(t.outcome, TrialOutcome::kNumericalFailure);
  EXPECT_NE(t.detail.find("sampled robot is not physical"), std::string::npos) << t.detail;
  EXPECT_NE(t.detail.find("MuJoCo rejected the model"), std::string::npos) << t.detail;
  EXPECT_TRUE(std::isinf(t.margins[0]));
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
  // Sampling and evaluation are separate: the design's point through EvaluateTrial gives the same row.
  Eigen::VectorXd u;
  c.design->Point(5, &u);
  EXPECT_EQ(u, first.u);
  const TrialRecord direct = EvaluateTrial(c, u, false);
  EXPECT_EQ(direct.metrics.max_position_error_m, first.metrics.max_position_error_m);
  EXPECT_EQ(direct.outcome, first.outcome);
  EXPECT_EQ(direct.inputs_json, first.inputs_json);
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

// The small campaign keeping 2 failures or worst trials and `random_count` drawn at random.
Campaign WithRandomRetention(int random_count, const std::string& extra = "") {
  std::string text = ReadSource(kData + "small.toml");
  text.replace(text.find("random_count = 2"), 16, "random_count = " + std::to_string(random_count));
  return ParseCampaign(text + extra, kData + "small.toml");
}

TEST(Campaign, TheRandomSampleKeepsItsSeriesOnTheFirstRunAndOnlyFailuresAndTheWorstAreRerun) {
  const Campaign c = WithRandomRetention(12);
  const std::string dir = FreshDir("sample_first_run");
  const CampaignSummary s = RunInto(c, dir, 2);
  const Ledger ledger(dir);
  const std::vector<std::int64_t> sample = RandomlyRetainedTrials(c, c.trials);
  std::set<std::int64_t> rerun;  // failures and the worst, less what the sample holds
  for (const std::int64_t i : ledger.NonPassing()) rerun.insert(i);
  for (const std::int64_t i : ledger.Worst(c.retention.worst_metric, c.retention.worst_count)) rerun.insert(i);
  for (const std::int64_t i : sample) rerun.erase(i);
  ASSERT_GT(sample.size(), 5u);
  ASSERT_FALSE(rerun.empty());
  EXPECT_EQ(s.series_rerun, static_cast<std::int64_t>(rerun.size()));  // the old code reran the sample too
  EXPECT_EQ(s.series_kept, static_cast<std::int64_t>(sample.size() + rerun.size()));
  // A series recorded on the first run is the one a rerun records, byte for byte.
  for (const std::int64_t i : sample) EXPECT_EQ(ledger.Series(i), ComputeTrial(c, i, true).series) << "trial " << i;
}

TEST(Campaign, SampledRowsWithoutTheirSeriesAreCompletedByTheRerun) {
  // An older dasr's ledger, killed between its rows and its series: the rows of the sample are there
  // without their series, which the next run computes, as it did before.
  const Campaign c = WithRandomRetention(12);
  const std::string whole = FreshDir("sample_whole"), part = FreshDir("sample_part");
  RunInto(c, whole, 2);
  RunInto(c, part, 1);
  {
    SQLite::Database db(part + "/" + Ledger::kFileName, SQLite::OPEN_READWRITE);
    db.exec("DELETE FROM series");
  }
  const CampaignSummary resumed = RunInto(c, part, 2);
  EXPECT_EQ(resumed.ran, 0);
  EXPECT_EQ(resumed.series_rerun, resumed.series_kept);
  const Ledger a(whole), b(part);
  EXPECT_EQ(a.ExportCsv(), b.ExportCsv());
  ASSERT_EQ(a.SeriesTrials(), b.SeriesTrials());
  for (const std::int64_t i : a.SeriesTrials()) EXPECT_EQ(a.Series(i), b.Series(i)) << "trial " << i;
}

TEST(Campaign, AnEarlyStopDrawsTheSampleWhenItStopsAndRerunsIt) {
  // Where an early stop falls is known only once every trial before it is recorded: nothing is
  // certain in advance, so the whole sample is rerun, the same for any thread count.
  const Campaign c = ParseCampaign(ReadSource(kData + "early_stop.toml") + "\n[retention]\nrandom_count = 6\n", kData + "early_stop.toml");
  const std::string a = FreshDir("early_sample1"), b = FreshDir("early_sample2");
  const CampaignSummary one = RunInto(c, a, 1), two = RunInto(c, b, 2);
  ASSERT_FALSE(one.stop_reason.empty());
  const std::vector<std::int64_t> sample = RandomlyRetainedTrials(c, one.recorded);
  EXPECT_EQ(Ledger(a).SeriesTrials(), sample);
  EXPECT_EQ(one.series_rerun, static_cast<std::int64_t>(sample.size()));
  EXPECT_EQ(Ledger(a).ExportCsv(), Ledger(b).ExportCsv());
  for (const std::int64_t i : sample) EXPECT_EQ(Ledger(a).Series(i), Ledger(b).Series(i)) << "trial " << i;
}

// The metric table reaches the ledger: its columns (read back through SQL by ExportCsv), the
// requirement parser and the retained series' columns.
TEST(Campaign, EveryTableMetricIsALedgerColumnARequirementAndTheSeriesHasItsNewColumns) {
  const Campaign c = LoadCampaign(kData + "small.toml");
  const std::string dir = FreshDir("metric_columns");
  RunInto(c, dir, 2);
  const Ledger ledger(dir);
  const std::string csv = ledger.ExportCsv();
  std::string header = "trial,outcome,detail,inputs,u,margins";
  for (const MetricDef& m : NumericMetrics()) header += std::string(",") + m.name;
  for (const TextMetricDef& m : TextMetrics()) header += std::string(",") + m.name;
  EXPECT_EQ(csv.substr(0, csv.find('\n')), header);
  for (const char* text : {"base_hold_end", "rate_ee_position_window", "rate_base_attitude_window"}) {
    EXPECT_GE(TextMetricIndex(text), 0) << text;
  }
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
  // 0 failures in n trials proves "met in >= 90% at 90% confidence" (anytime-valid) once the mixture
  // evidence (1 - 0.9^(n+1)) / ((n + 1) 0.9^n 0.1) reaches 10: n >= 34 (a single fixed-n look would
  // need 22), checked every 5 trials: it stops at 35.
  EXPECT_EQ(one.recorded, 35);
  EXPECT_EQ(two.recorded, 35);
  EXPECT_EQ(Ledger(a).ExportCsv(), Ledger(b).ExportCsv());
  EXPECT_EQ(Ledger(a).Manifest("stopped_at"), "35");
  EXPECT_NE(Ledger(a).Manifest("stop_reason").find("proved after 35 trials"), std::string::npos);
  EXPECT_EQ(RunInto(c, a, 2).ran, 0);  // a stopped campaign stays stopped
}

// The small campaign with `[sampling] design = kind`.
Campaign WithDesign(const std::string& kind) {
  return ParseCampaign(ReadSource(kData + "small.toml") + "\n[sampling]\ndesign = \"" + kind + "\"\n", kData + "small.toml");
}

TEST(Campaign, EveryDesignGivesIdenticalRowsForAnyThreadCountAndStoresU) {
  for (const char* kind : {"sobol", "lhs"}) {
    const Campaign c = WithDesign(kind);
    ASSERT_EQ(ToString(c.design->kind()), std::string(kind));
    const std::string a = FreshDir(std::string(kind) + "1"), b = FreshDir(std::string(kind) + "2");
    RunInto(c, a, 1);
    RunInto(c, b, 2);
    EXPECT_EQ(Ledger(a).ExportCsv(), Ledger(b).ExportCsv()) << kind;
    // Each row holds its design point, which reads back bit for bit.
    for (const Ledger::Row& row : Ledger(a).Rows()) {
      Eigen::VectorXd u;
      c.design->Point(row.trial, &u);
      ASSERT_EQ(ParseU(row.u), u) << kind << " trial " << row.trial;
    }
  }
  // The designs are different point sets.
  EXPECT_NE(RunTrial(WithDesign("sobol"), 3, false).inputs_json, RunTrial(WithDesign("random"), 3, false).inputs_json);
}

TEST(Campaign, EarlyStopNeedsIndependentTrials) {
  std::string text = ReadSource(kData + "early_stop.toml") + "\n[sampling]\ndesign = \"sobol\"\n";
  testing::ExpectInputError([&] { ParseCampaign(text, kData + "early_stop.toml"); }, "early_stop_sobol", kData + "early_stop.toml",
                            {"sampling.design", "independent trials", "random"});
}

TEST(Campaign, ATrialReplaysFromItsStoredUAndAnyUIsATrial) {
  const Campaign c = LoadCampaign(kData + "small.toml");
  const std::string dir = FreshDir("replay_u");
  RunInto(c, dir, 2);
  for (const Ledger::Row& stored : Ledger(dir).Rows()) {
    TrialRecord again = EvaluateTrial(c, ParseU(stored.u), false);
    again.index = stored.trial;
    const Ledger::Row row = Ledger::RowOf(again);
    EXPECT_EQ(row.inputs, stored.inputs);
    EXPECT_EQ(row.outcome, stored.outcome);
    ASSERT_EQ(row.metrics.size(), stored.metrics.size());
    for (std::size_t i = 0; i < row.metrics.size(); ++i) {
      EXPECT_TRUE(row.metrics[i] == stored.metrics[i] || (std::isnan(row.metrics[i]) && std::isnan(stored.metrics[i])))
          << "trial " << stored.trial << " metric " << i;
    }
  }
  // A point no design drew (as a search algorithm picks it): a trial like any other, deterministic.
  const Eigen::VectorXd u = Eigen::VectorXd::LinSpaced(c.inputs.dimension(), -2.5, 2.5);
  const TrialRecord a = EvaluateTrial(c, u, false), b = EvaluateTrial(c, u, false);
  EXPECT_EQ(a.inputs_json, b.inputs_json);
  EXPECT_EQ(a.metrics.max_position_error_m, b.metrics.max_position_error_m);
  EXPECT_THROW(EvaluateTrial(c, Eigen::VectorXd::Zero(c.inputs.dimension() + 1), false), std::invalid_argument);
  Eigen::VectorXd bad = u;
  bad[0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(EvaluateTrial(c, bad, false), std::invalid_argument);
}

TEST(Campaign, TheInputSpaceIsTheDispersionsInFileOrder) {
  const Campaign c = LoadCampaign(kData + "small.toml");
  // normal 1, inertia 6, rotation within 10 deg 3, truncated normal 1, log-normal 1, choice 1,
  // uniform per component on a 3-vector 3, normal 1.
  const std::vector<int> sizes = {1, 6, 3, 1, 1, 1, 3, 1};
  ASSERT_EQ(c.inputs.inputs().size(), sizes.size());
  int offset = 0;
  for (std::size_t i = 0; i < sizes.size(); ++i) {
    EXPECT_EQ(c.inputs.inputs()[i].size, sizes[i]) << i;
    EXPECT_EQ(c.inputs.inputs()[i].offset, offset) << i;
    offset += sizes[i];
  }
  EXPECT_EQ(c.inputs.dimension(), 17);
  EXPECT_EQ(c.design->dimension(), 17);
  EXPECT_NE(c.inputs.Describe().find("input space: d = 17 standard normals"), std::string::npos) << c.inputs.Describe();
}

TEST(Campaign, ULedgerTextRoundTripsEveryDouble) {
  Eigen::VectorXd u(6);
  u << 0.1, -0.0, 5e-324, std::nextafter(1.0, 2.0), -37.5, 1e308;
  const Eigen::VectorXd back = ParseU(UJson(u));
  ASSERT_EQ(back.size(), u.size());
  for (int i = 0; i < u.size(); ++i) EXPECT_EQ(std::memcmp(&back[i], &u[i], sizeof(double)), 0) << i;
  EXPECT_THROW(ParseU("{\"a\": 1}"), std::invalid_argument);
  EXPECT_THROW(ParseU("[1, \"x\"]"), std::invalid_argument);
}

TEST(Campaign, ADatabaseOfAnOlderDasrIsRefusedWithAClearMessage) {
  const Campaign c = LoadCampaign(kData + "small.toml");
  const std::string dir = FreshDir("old_version");
  RunInto(c, dir, 2);
  {  // what an earlier dasr wrote: no u column
    SQLite::Database db(dir + "/campaign.sqlite", SQLite::OPEN_READWRITE);
    db.exec("ALTER TABLE trials DROP COLUMN u");
  }
  testing::ExpectInputError([&] { RunInto(c, dir, 2); }, "old_version", dir, {"older dasr", "no column u", "--fresh"});
  testing::ExpectInputError([&] { Ledger{dir}; }, "old_version", dir, {"older dasr"});
}

TEST(Campaign, AnEarlyStoppingCampaignNeedsAStopRuleAndMakesNoFileWithout) {
  const Campaign c = LoadCampaign(kData + "early_stop.toml");
  CampaignRunOptions options;
  options.out_dir = FreshDir("no_rule");
  options.progress = false;
  EXPECT_THROW(RunCampaign(c, options), std::invalid_argument);
  EXPECT_FALSE(std::filesystem::exists(std::filesystem::path(options.out_dir) / "campaign.sqlite"));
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
        MalformedCase{"plant_servo_gain", "max_position_error_m < 2e-3\"]", "max_position_error_m < 2e-3\"]\n[plant]\nmodel = \"dynamic\"\nservo_gain = -1",
                      {"plant.servo_gain", "> 0", "-1"}},
        MalformedCase{"plant_servo_key_on_kinematic", "max_position_error_m < 2e-3\"]", "max_position_error_m < 2e-3\"]\n[plant]\nwheel_servo_gain = 5",
                      {"plant.wheel_servo_gain", "model = \"dynamic\""}},
        // A servo dispersion on a kinematic plant would change nothing: refused.
        MalformedCase{"servo_dispersion_on_kinematic_plant", "parameter = \"robot.base.mass_kg\"", "parameter = \"plant.servo_gain\"",
                      {"dispersions[0].parameter", "dynamic plant only"}},
        MalformedCase{"bad_design", "random_count = 2", "random_count = 2\n[sampling]\ndesign = \"halton\"",
                      {"sampling.design", "expected one of", "halton"}},
        // Issue 13: integers are range-checked as the file's 64-bit value before they are narrowed. A stride of
        // 2^32 once became 0 as an int and divided by zero while keeping a series; 2^32 + 1 random trials became 1.
        MalformedCase{"huge_series_stride", "random_count = 2", "random_count = 2\nseries_stride = 4294967296",
                      {"retention.series_stride", "must be at most 2147483647", "4294967296"}},
        MalformedCase{"zero_series_stride", "random_count = 2", "random_count = 2\nseries_stride = 0",
                      {"retention.series_stride", "must be >= 1", "0"}},
        MalformedCase{"huge_random_count", "random_count = 2", "random_count = 4294967297",
                      {"retention.random_count", "must be at most 2147483647", "4294967297"}},
        MalformedCase{"huge_worst_count", "worst_count = 2", "worst_count = 4294967296",
                      {"retention.worst_count", "must be at most 2147483647", "4294967296"}},
        MalformedCase{"huge_check_every", "random_count = 2",
                      "random_count = 2\n[early_stop]\npass_rate_interval_width = 0.1\ncheck_every = 9223372036854775807",
                      {"early_stop.check_every", "must be at most 4294967296", "9223372036854775807"}},
        MalformedCase{"negative_seed", "seed = 7", "seed = -7", {"seed", "must be >= 0", "-7"}},
        // Issue 13: 4e12 trials once grew the to-do list until memory ran out; 2^32 is also the Sobol' limit.
        MalformedCase{"too_many_trials", "trials = 40", "trials = 4000000000000",
                      {"trials", "must be at most 4294967296", "Sobol'", "4000000000000"}},
        MalformedCase{"huge_index", "robot.mission_arm.links[1].mass_kg", "robot.mission_arm.links[4294967297].mass_kg",
                      {"dispersions[3].parameter", "out of range", "4294967297"}},
        MalformedCase{"index_past_the_arm", "robot.mission_arm.links[1].mass_kg", "robot.mission_arm.links[6].mass_kg",
                      {"dispersions[3].parameter", "the arm has links 0 to 5"}},
        MalformedCase{"same_input_twice", "parameter = \"planner.k_0_per_s\"", "parameter = \"planner.k_e_per_s\"",
                      {"dispersions[5].parameter", "input name 'planner.k_e_per_s'", "its own 'name'"}},
        MalformedCase{"missing_scenario", "scenario = \"../short_S1.toml\"", "scenario = \"../nothing.toml\"",
                    {"nothing.toml", "cannot open"}}),
    [](const ::testing::TestParamInfo<MalformedCase>& info) { return info.param.name; });

}  // namespace
}  // namespace dasr
