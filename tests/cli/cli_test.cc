// The dasr program as a user runs it: exit codes and what it prints.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <vector>
#include <string>

#include <SQLiteCpp/SQLiteCpp.h>
#include <nlohmann/json.hpp>

#include "support/program.h"

namespace {

using dasr::testing::Dasr;
using dasr::testing::ReadAll;
using dasr::testing::Result;
using dasr::testing::TempDir;

TEST(Cli, RobotPrintsTheReferenceRobotSummaryBesideThePaper) {
  const Result run = Dasr("robot");
  EXPECT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("438.000 kg"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("[0.786400, 0.301200, 0.480700]"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("[-0.0000, -23.7500, 179.0000]"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("paper (eqs. 32-33)"), std::string::npos) << run.output;
}

TEST(Cli, RobotLoadsAUserFile) {
  const Result run = Dasr(std::string("robot ") + DASR_SOURCE_DIR + "/campaigns/robots/paper.toml");
  EXPECT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("total                    438.000 kg"), std::string::npos) << run.output;
}

TEST(Cli, BadRobotFileExitsWithCode2AndNamesFileKeyAndValue) {
  const std::filesystem::path path = TempDir("cli_bad_robot.toml");
  std::string text = ReadAll(std::string(DASR_SOURCE_DIR) + "/campaigns/robots/paper.toml");
  text.replace(text.find("mass_kg = 400.0"), 15, "mass_kg = -400.0");
  std::ofstream(path) << text;
  const Result run = Dasr("robot " + path.string());
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find(path.string() + ":"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("base.mass_kg: must be > 0 (got -400.0)"), std::string::npos) << run.output;
  std::filesystem::remove(path);
}

TEST(Cli, MissingFileAndBadArgumentsExitWithCode2) {
  EXPECT_EQ(Dasr("robot /nonexistent.toml").exit_code, 2);
  EXPECT_EQ(Dasr("no-such-command").exit_code, 2);
  EXPECT_EQ(Dasr("").exit_code, 2);
  EXPECT_EQ(Dasr("--help").exit_code, 0);
}

}  // namespace

namespace {

TEST(Cli, ScenarioJsonHasEveryKeyOfTheIssue) {
  const Result run = Dasr("scenario S1 --json");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const nlohmann::json j = nlohmann::json::parse(run.output);
  for (const char* key : {"max_position_error_m", "max_attitude_error_deg", "final_position_error_m",
                          "final_attitude_error_deg", "singular_interval_s", "max_base_position_error_m",
                          "max_base_attitude_error_deg", "momentum_residual", "planner", "steps"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["planner"], "pose_feedback");
  EXPECT_EQ(j["steps"], 20000);
  ASSERT_TRUE(j["singular_interval_s"].is_array());
  EXPECT_LT(j["singular_interval_s"][0].get<double>(), j["singular_interval_s"][1].get<double>());
  EXPECT_LT(j["final_position_error_m"].get<double>(), 1e-9);
}

// One metric table feeds both: every metric column of `dasr export` is a key of `dasr scenario --json`
// (the singular interval's two columns are its one pair), and the JSON has no metric the ledger lacks.
TEST(Cli, ScenarioJsonKeysAreTheLedgersMetricColumns) {
  const std::filesystem::path dir = TempDir("json_keys");
  ASSERT_EQ(Dasr("run " + std::string(DASR_SOURCE_DIR) + "/tests/data/campaigns/failing.toml --no-report --out " + dir.string()).exit_code, 0);
  const std::filesystem::path csv = dir / "trials.csv";
  ASSERT_EQ(Dasr("export " + dir.string() + " --output " + csv.string()).exit_code, 0);
  std::ifstream in(csv);
  std::string header;
  std::getline(in, header);
  std::vector<std::string> columns;
  std::stringstream cells(header);
  for (std::string cell; std::getline(cells, cell, ',');) columns.push_back(cell);
  ASSERT_GT(columns.size(), 6u);
  ASSERT_EQ(std::vector<std::string>(columns.begin(), columns.begin() + 6),
            (std::vector<std::string>{"trial", "outcome", "detail", "inputs", "u", "margins"}));
  const Result run = Dasr("scenario S1 --json");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const nlohmann::json j = nlohmann::json::parse(run.output);
  std::set<std::string> keys;
  for (std::size_t i = 6; i < columns.size(); ++i) {
    std::string key = columns[i];
    for (const char* end : {"_start_s", "_end_s"}) {
      const std::string suffix = end;
      if (key.size() > suffix.size() && key.compare(key.size() - suffix.size(), suffix.size(), suffix) == 0 &&
          key != "base_hold_end") {
        key = key.substr(0, key.size() - suffix.size()) + "_interval_s";
      }
    }
    EXPECT_TRUE(j.contains(key)) << columns[i] << " (as " << key << ")";
    keys.insert(key);
  }
  for (const auto& [key, value] : j.items()) {
    if (key == "scenario" || key == "planner" || key == "outcome" || key == "message") continue;
    EXPECT_TRUE(keys.count(key)) << key << " is in the JSON but not a ledger column";
  }
}

TEST(Cli, ScenarioPlannerOverrideAndSeries) {
  const std::filesystem::path csv = TempDir("cli_series.csv");
  const Result run = Dasr("scenario S1 --json --planner open_loop --series " + csv.string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const nlohmann::json j = nlohmann::json::parse(run.output);
  EXPECT_EQ(j["planner"], "open_loop");
  EXPECT_GT(j["final_position_error_m"].get<double>(), 1e-4);  // the error stays
  std::ifstream in(csv);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("t_s,ee_ex_m", 0), 0u) << header;
  int rows = 0;
  for (std::string line; std::getline(in, line);) ++rows;
  EXPECT_EQ(rows, 20000);
  std::filesystem::remove(csv);
  EXPECT_EQ(Dasr("scenario S1 --planner magic").exit_code, 2);
  EXPECT_EQ(Dasr("scenario /nonexistent.toml").exit_code, 2);
}

TEST(Cli, PaperWritesSeriesFiguresAndTheComparisonTable) {
  const std::filesystem::path dir = TempDir("cli_paper");
  const Result run = Dasr("paper " + dir.string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  for (const char* f : {"S1_pose_feedback.csv", "S1_open_loop.csv", "S2_pose_feedback.csv", "S2_open_loop.csv",
                        "fig3_S1_end_effector_position_error.svg", "fig4_S1_end_effector_attitude_error.svg",
                        "fig5_S1_base_velocity.svg", "fig6_S2_base_velocity.svg", "fig7_S2_base_position_error.svg",
                        "fig8_S2_base_attitude_error.svg", "comparison.md"}) {
    ASSERT_TRUE(std::filesystem::exists(dir / f)) << f;
    EXPECT_GT(std::filesystem::file_size(dir / f), 1000u) << f;
  }
  const std::string text = ReadAll(dir / "fig3_S1_end_effector_position_error.svg");
  EXPECT_NE(text.find("<svg"), std::string::npos);
  EXPECT_NE(text.find("<path"), std::string::npos);  // curves were drawn
  const std::string table = ReadAll(dir / "comparison.md");
  EXPECT_NE(table.find("4.521e-4 m"), std::string::npos);
  EXPECT_NE(table.find("G3"), std::string::npos);
  std::filesystem::remove_all(dir);
}

}  // namespace

namespace {

int RowsIn(const std::filesystem::path& dir) {
  const Result r = Dasr("export " + dir.string() + " --output " + (dir / "probe.csv").string());
  if (r.exit_code != 0) return 0;
  int rows = -1;  // the header
  std::ifstream in(dir / "probe.csv");
  for (std::string line; std::getline(in, line);) ++rows;
  return rows;
}

// Every retained series of DIR's ledger, as "trial: csv" lines in trial order.
std::string SeriesIn(const std::filesystem::path& dir) {
  SQLite::Database db((dir / "campaign.sqlite").string(), SQLite::OPEN_READONLY);
  SQLite::Statement q(db, "SELECT trial, csv FROM series ORDER BY trial");
  std::string out;
  while (q.executeStep()) out += std::to_string(q.getColumn(0).getInt64()) + ": " + q.getColumn(1).getString() + "\n";
  return out;
}

TEST(Cli, AKilledCampaignResumesToTheRowsOfAnUninterruptedRun) {
  // The default campaign: 64 S1 trials, about 5 s on 2 threads. Kill it with SIGKILL part-way.
  const std::filesystem::path killed = TempDir("killed"), whole = TempDir("whole");
  const std::string campaign = dasr::testing::KillableCampaign();
  const pid_t pid = dasr::testing::StartDasr({"run", campaign, "--threads", "2", "--out", killed.string()});
  ASSERT_GE(pid, 0);
  int rows = 0;
  for (int i = 0; i < 600 && rows < 8; ++i) {  // until some rows are committed (at most 60 s)
    usleep(100000);
    rows = RowsIn(killed);
  }
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the campaign finished before it could be killed";
  const int at_kill = RowsIn(killed);
  std::printf("measured: killed with %d of 64 rows committed\n", at_kill);
  EXPECT_GT(at_kill, 0);
  EXPECT_LT(at_kill, 64);

  const Result resumed = Dasr("run " + campaign + " --threads 2 --out " + killed.string());
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  EXPECT_NE(resumed.output.find("64 of 64 trials recorded (" + std::to_string(64 - at_kill) + " this run"), std::string::npos)
      << resumed.output;
  const Result uninterrupted = Dasr("run " + campaign + " --threads 1 --out " + whole.string());
  ASSERT_EQ(uninterrupted.exit_code, 0) << uninterrupted.output;
  ASSERT_EQ(Dasr("export " + killed.string()).exit_code, 0);
  ASSERT_EQ(Dasr("export " + whole.string()).exit_code, 0);
  EXPECT_EQ(ReadAll(killed / "trials.csv"), ReadAll(whole / "trials.csv"));
  // The series too: the random sample's, committed with their rows before the kill, and the rest.
  EXPECT_EQ(SeriesIn(killed), SeriesIn(whole));

  // A finished campaign does nothing when rerun; a replay reproduces its row bit for bit.
  const Result again = Dasr("run " + campaign + " --out " + killed.string());
  EXPECT_NE(again.output.find("(0 this run"), std::string::npos) << again.output;
  const Result replay = Dasr("replay " + killed.string() + " 17");
  EXPECT_EQ(replay.exit_code, 0) << replay.output;
  EXPECT_NE(replay.output.find("bit-for-bit identical"), std::string::npos) << replay.output;
  EXPECT_NE(replay.output.find("\nu ["), std::string::npos) << replay.output;  // from its stored point u
  EXPECT_TRUE(std::filesystem::exists(killed / "replay_trial_17.csv"));
}

TEST(Cli, DryRunPrintsTheInputSpaceAndTrialZeroAndWritesNothing) {
  const std::filesystem::path out = TempDir("dry_run");
  const Result r = Dasr("run " + dasr::testing::TestCampaign("small") + " --dry-run --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("input space: d = 17 standard normals"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("u[1..6]    d_i = 6  robot.base.inertia_kgm2 [kg m^2]: inertia"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("trial 0: u = ["), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("  robot.base.mass_kg = "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("design random (nothing is run)"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(out)) << "a dry run wrote files";
}

TEST(Cli, TheReadmeListsExactlyTheParameterTable) {
  const Result r = Dasr("run --list-parameters");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("robot.mission_arm.links[i].mass_kg"), std::string::npos) << r.output;
  const std::string readme = ReadAll(std::string(DASR_SOURCE_DIR) + "/README.md");
  const std::string begin = "<!-- parameters: generated by `dasr run --list-parameters` -->\n```\n";
  const std::size_t from = readme.find(begin), to = readme.find("```\n<!-- end of parameters -->");
  ASSERT_NE(from, std::string::npos);
  ASSERT_NE(to, std::string::npos);
  EXPECT_EQ(readme.substr(from + begin.size(), to - from - begin.size()), r.output)
      << "README.md's parameter list is not the table: paste the output of dasr run --list-parameters";
}

TEST(Cli, MergedShardsEqualASingleRun) {
  const std::string campaign = std::string(DASR_SOURCE_DIR) + "/tests/data/campaigns/small.toml";
  const std::filesystem::path a = TempDir("shard0"), b = TempDir("shard1"), merged = TempDir("merged"), whole = TempDir("single");
  ASSERT_EQ(Dasr("run " + campaign + " --shard 0/2 --out " + a.string()).exit_code, 0);
  ASSERT_EQ(Dasr("run " + campaign + " --shard 1/2 --out " + b.string()).exit_code, 0);
  const Result m = Dasr("merge " + merged.string() + " " + a.string() + " " + b.string());
  ASSERT_EQ(m.exit_code, 0) << m.output;
  EXPECT_NE(m.output.find("40 of 40 trials"), std::string::npos) << m.output;
  ASSERT_EQ(Dasr("run " + campaign + " --threads 1 --out " + whole.string()).exit_code, 0);
  ASSERT_EQ(Dasr("export " + merged.string()).exit_code, 0);
  ASSERT_EQ(Dasr("export " + whole.string()).exit_code, 0);
  EXPECT_EQ(ReadAll(merged / "trials.csv"), ReadAll(whole / "trials.csv"));
  // A shard of another campaign is refused.
  const Result other = Dasr("merge " + merged.string() + " " + TempDir("nothing").string());
  EXPECT_EQ(other.exit_code, 2);
}

TEST(Cli, StatsReportsPassRatesRequirementsAndFailureDrivers) {
  const std::filesystem::path dir = TempDir("stats");
  ASSERT_EQ(Dasr("run " + std::string(DASR_SOURCE_DIR) + "/tests/data/campaigns/failing.toml --out " + dir.string()).exit_code, 0);
  const Result r = Dasr("stats " + dir.string() + " --confidence 0.95");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // 6 of 10 pass: the exact 95% Clopper-Pearson interval is [0.2624, 0.8784].
  EXPECT_NE(r.output.find("pass rate 6/10 = 0.6000, Clopper-Pearson interval [0.2624, 0.8784]"), std::string::npos) << r.output;
  // The sampled base mass decides failure (negative masses fail): a strong negative rank correlation.
  EXPECT_NE(r.output.find("with failure: robot.base.mass_kg (-0.8"), std::string::npos) << r.output;
  EXPECT_EQ(Dasr("stats /nonexistent").exit_code, 2);
}

TEST(Cli, FitIdentifiesTheRatesAndFitsThemAgainstTheGains) {
  const std::filesystem::path dir = TempDir("fit");
  std::filesystem::create_directories(dir);
  // The small campaign on a path that comes to rest after 0.1 s (short_S1's still moves at its end).
  std::ofstream(dir / "settle.toml") << dasr::testing::TestCampaignText("small", "settle_S1.toml");
  ASSERT_EQ(Dasr("run " + (dir / "settle.toml").string() + " --out " + (dir / "out").string()).exit_code, 0);
  const Result r = Dasr("fit " + (dir / "out").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // Exact momentum, small plant mismatch: the end-effector position rate is the chosen gain.
  const std::size_t at = r.output.find("end-effector position");
  ASSERT_NE(at, std::string::npos) << r.output;
  int trials = 0;
  double alpha = 0.0;
  ASSERT_EQ(std::sscanf(r.output.c_str() + at, "end-effector position %d %lf", &trials, &alpha), 2) << r.output;
  EXPECT_EQ(trials, 40);
  EXPECT_NEAR(alpha, 1.0, 0.01) << r.output;
  EXPECT_NE(r.output.find("base position                 0             no decay windows"), std::string::npos) << r.output;
  // Why: no pulse excites the base; every end-effector window ran to the horizon.
  EXPECT_NE(r.output.find("base position: decay window in 0 of 40 trials; none in 40 no_event"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("end-effector position: decay window in 40 of 40 trials\n"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("warning:"), std::string::npos) << r.output;
}

TEST(Cli, BadCampaignFilesExitWithCode2AndLeaveNoDatabase) {
  const std::filesystem::path dir = TempDir("bad_campaign");
  std::filesystem::create_directories(dir);
  std::string text = dasr::testing::TestCampaignText("small");
  text.replace(text.find("trials = 40"), 11, "trials = -40");
  std::ofstream(dir / "bad.toml") << text;
  const Result r = Dasr("run " + (dir / "bad.toml").string() + " --out " + (dir / "out").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("trials: must be a positive number of trials (got -40)"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "out")) << "a rejected campaign left files behind";
  EXPECT_EQ(Dasr("export /nonexistent").exit_code, 2);
  EXPECT_EQ(Dasr("replay /nonexistent 3").exit_code, 2);
}

TEST(Cli, HugeIntegersInACampaignExitWithCode2NamingKeyAndValue) {
  // Issue 13: each once passed its check as a 64-bit integer and went wrong after narrowing: a stride
  // of 2^32 divided by zero (SIGFPE), links[2^32 + 1] changed links[1], 4e12 trials ran out of memory.
  const std::filesystem::path dir = TempDir("huge_integers");
  std::filesystem::create_directories(dir);
  const struct {
    std::string from, to, expected;
  } cases[] = {
      {"random_count = 2", "random_count = 2\nseries_stride = 4294967296",
       "retention.series_stride: must be at most 2147483647 (got 4294967296)"},
      {"random_count = 2", "random_count = 4294967297", "retention.random_count: must be at most 2147483647 (got 4294967297)"},
      {"robot.mission_arm.links[1].mass_kg", "robot.mission_arm.links[4294967297].mass_kg", "4294967297"},
      {"trials = 40", "trials = 4000000000000", "trials: must be at most 4294967296"},
  };
  for (const auto& c : cases) {
    std::string text = dasr::testing::TestCampaignText("small");
    text.replace(text.find(c.from), c.from.size(), c.to);
    std::ofstream(dir / "huge.toml") << text;
    const Result r = Dasr("run " + (dir / "huge.toml").string() + " --threads 1 --no-report --out " + (dir / "out").string());
    EXPECT_EQ(r.exit_code, 2) << c.to << "\n" << r.output;
    EXPECT_NE(r.output.find((dir / "huge.toml").string() + ":"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(c.expected), std::string::npos) << c.to << "\n" << r.output;
    EXPECT_FALSE(std::filesystem::exists(dir / "out")) << "a rejected campaign left files behind";
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
