// Falsification as a campaign (issue 18): every evaluation a ledger row with its generation, the
// same rows for 1 and 2 threads, the counterexample printed with its inputs and replayed bit for
// bit, a search killed with SIGKILL resuming to the rows and counterexample of an uninterrupted one,
// random sampling with the campaign's seed running the campaign's own trials, and bad input named.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>

#include "campaign/campaign.h"
#include "campaign/ledger.h"
#include "campaign/run_falsify.h"
#include "campaign/sampling_design.h"
#include "support/kill_at.h"
#include "support/program.h"

namespace dasr {
namespace {

using testing::Dasr;
using testing::ReadAll;
using testing::Result;
using testing::TempDir;

// The test campaign with its scenario named by absolute path, `edit` applied (from -> to).
std::string CampaignText(const std::vector<std::pair<std::string, std::string>>& edits = {}) {
  std::string text = ReadAll(testing::TestCampaign("falsify_small"));
  const auto replace = [&](const std::string& from, const std::string& to) {
    const std::size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
  };
  replace("\"../half_second_S1.toml\"", "\"" + std::string(DASR_SOURCE_DIR) + "/tests/data/half_second_S1.toml\"");
  for (const auto& [from, to] : edits) replace(from, to);
  return text;
}

std::string WriteCampaign(const std::string& name, const std::string& text) {
  const std::filesystem::path dir = TempDir(name);
  const std::string file = dir.string() + ".toml";
  std::ofstream(file) << text;
  return file;
}

FalsifySummary RunInto(const Campaign& c, const std::string& dir, int threads) {
  FalsifyRun run;
  run.falsify = c.falsify;
  run.run.out_dir = dir;
  run.run.threads = threads;
  run.run.progress = false;
  return RunFalsifyCampaign(SearchedCampaign(c, run.falsify), run);
}

// Everything a ledger's rows say, with each row's generation and place.
std::string Contents(const std::string& dir) {
  const Ledger ledger(dir);
  std::string text = ledger.ExportCsv();
  for (const SubsetPoint& p : ledger.SubsetPoints()) {
    text += std::to_string(p.index) + " " + std::to_string(p.level) + " " + std::to_string(p.chain) + "\n";
  }
  return text;
}

TEST(FalsifyCampaign, EveryEvaluationIsARowWithItsGenerationAndThreadsChangeNothing) {
  const Campaign c = ParseCampaign(CampaignText({{"budget = 400", "budget = 60\nstop_at_violation = false"}}), "falsify_small.toml");
  const std::string one = TempDir("falsify_one").string(), two = TempDir("falsify_two").string();
  const FalsifySummary a = RunInto(c, one, 1), b = RunInto(c, two, 2);
  EXPECT_EQ(a.search.evaluations, 60);
  EXPECT_EQ(a.rows.recorded, 60);
  EXPECT_EQ(Contents(one), Contents(two));
  EXPECT_EQ(a.counterexample, b.counterexample);
  const std::vector<SubsetPoint> places = Ledger(one).SubsetPoints();
  ASSERT_EQ(places.size(), 60u);
  for (const SubsetPoint& p : places) {
    EXPECT_EQ(p.level, p.index / 10);  // population 10
    EXPECT_EQ(p.chain, p.index % 10);
  }
  // Evaluation 0 is the box's centre: the nominal inputs, u = 0.
  EXPECT_EQ(Ledger(one).StoredRow(0)->u, UJson(Eigen::VectorXd::Zero(c.inputs.dimension())));
  // Run again, it reads its rows and runs nothing.
  const FalsifySummary again = RunInto(c, one, 2);
  EXPECT_EQ(again.rows.ran, 0);
  EXPECT_EQ(again.counterexample, a.counterexample);
}

TEST(FalsifyCampaign, RandomSamplingWithTheCampaignsSeedRunsTheCampaignsOwnTrials) {
  const Campaign c = ParseCampaign(CampaignText({{"budget = 400", "budget = 25\nmethod = \"random\""}}), "falsify_small.toml");
  const std::string dir = TempDir("falsify_random").string();
  RunInto(c, dir, 2);
  const std::vector<Ledger::Row> rows = Ledger(dir).Rows();
  ASSERT_EQ(rows.size(), 25u);
  for (const Ledger::Row& row : rows) {
    Eigen::VectorXd u;
    c.design->Point(row.trial, &u);
    EXPECT_EQ(row.u, UJson(u)) << row.trial;
  }
}

TEST(FalsifyCampaign, PrintsTheCounterexampleWhichReplaysBitForBit) {
  const std::string file = WriteCampaign("falsify_cli", CampaignText());
  const std::string dir = TempDir("falsify_cli_out").string();
  const Result r = Dasr("falsify " + file + " --threads 2 --out " + dir);
  std::printf("%s", r.output.c_str());
  ASSERT_EQ(r.exit_code, 1) << r.output;  // a violation found
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.output, m, std::regex("counterexample: trial ([0-9]+), robustness (-?[0-9.e+-]+)"))) << r.output;
  const std::string trial = m[1];
  EXPECT_LE(std::stod(m[2]), 0.0);
  EXPECT_NE(r.output.find("robot.base.mass_kg"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("at u = 0 (nominal)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("replay " + dir + " " + trial), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("report: " + dir + "/report/report.html"), std::string::npos) << r.output;
  const Result replay = Dasr("replay " + dir + " " + trial);
  EXPECT_EQ(replay.exit_code, 0) << replay.output;
  EXPECT_NE(replay.output.find("bit-for-bit identical"), std::string::npos) << replay.output;
  // The report of the search, written at its end: what it found, the robustness against evaluations, the
  // counterexample's signals.
  const std::string md = ReadAll(std::filesystem::path(dir) / "report" / "report.md");
  EXPECT_NE(md.find("## Falsification"), std::string::npos) << md;
  EXPECT_NE(md.find("| first violation | trial " + trial + " (evaluation "), std::string::npos) << md;
  EXPECT_NE(md.find("| robot.base.mass\\_kg | 400 | "), std::string::npos) << md;
  EXPECT_NE(md.find("the search by cmaes found a counterexample"), std::string::npos) << md;
  for (const char* figure : {"search_progress.svg", "search_counterexample.svg"}) {
    EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(dir) / "report" / "figures" / figure)) << figure;
  }
  // The same folder for another search is refused; another requirement is named.
  const Result other = Dasr("falsify " + file + " --seed 5 --out " + dir);
  EXPECT_EQ(other.exit_code, 2) << other.output;
  EXPECT_NE(other.output.find("holds the rows of another search"), std::string::npos) << other.output;
  const Result unknown = Dasr("falsify " + file + " --requirement 'max_position_error_m < 1' --out " + dir);
  EXPECT_EQ(unknown.exit_code, 2) << unknown.output;
  EXPECT_NE(unknown.output.find("--requirement 'max_position_error_m < 1': not one of"), std::string::npos) << unknown.output;
  std::filesystem::remove(file);
}

TEST(FalsifyCampaign, AKilledSearchResumesToTheRowsAndCounterexampleOfAnUninterruptedOne) {
#ifdef DASR_SANITIZED
  const std::string budget = "budget = 120";
#else
  const std::string budget = "budget = 1200";
#endif
  // Every evaluation counts: the search goes on past the first violation to the budget.
  const std::string file = WriteCampaign("falsify_kill", CampaignText({{"budget = 400", budget + "\nstop_at_violation = false"}}));
  const std::filesystem::path killed = TempDir("falsify_killed"), whole = TempDir("falsify_whole");
  const int total = std::stoi(budget.substr(9));
  for (const int moment : {total / 5, total / 2}) {
    ASSERT_TRUE(testing::KillAtRows({"falsify", file, "--threads", "2", "--out", killed.string()}, killed, moment))
        << "the search finished before it could be killed at " << moment << " rows";
  }
  const Result resumed = Dasr("falsify " + file + " --threads 2 --out " + killed.string());
  const Result uninterrupted = Dasr("falsify " + file + " --threads 1 --out " + whole.string());
  EXPECT_EQ(resumed.exit_code, uninterrupted.exit_code) << resumed.output;
  EXPECT_EQ(Contents(killed.string()), Contents(whole.string()));
  const auto found = [](const std::string& out, const std::string& dir) {
    const std::size_t at = out.find("falsification of ");  // what it found (the lines before differ in their timing)
    std::string tail = at == std::string::npos ? "" : out.substr(at);
    for (std::size_t p; (p = tail.find(dir)) != std::string::npos;) tail.replace(p, dir.size(), "DIR");
    return tail;
  };
  EXPECT_FALSE(found(resumed.output, killed.string()).empty()) << resumed.output;
  EXPECT_EQ(found(resumed.output, killed.string()), found(uninterrupted.output, whole.string()));
  std::filesystem::remove(file);
}

TEST(FalsifyCampaign, BadKeysAreNamed) {
  for (const auto& [from, to, expected] : std::vector<std::tuple<std::string, std::string, std::string>>{
           {"budget = 400", "budget = 400\nmethod = \"anneal\"", "method"},
           {"budget = 400", "budget = 0", "budget"},
           {"population = 10", "population = 3", "population"},
           {"requirement = \"max_base_position_error_m < 1e-11\"", "requirement = \"max_base_position_error_m < 1\"",
            "must be one of the campaign's requirements"},
           {"budget = 400", "budget = 400\nsigma = 2", "sigma"}}) {
    const std::string file = WriteCampaign("falsify_bad", CampaignText({{from, to}}));
    const Result r = Dasr("falsify " + file + " --out " + TempDir("falsify_bad_out").string());
    EXPECT_EQ(r.exit_code, 2) << to << ": " << r.output;
    EXPECT_NE(r.output.find(file), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(expected), std::string::npos) << r.output;
    std::filesystem::remove(file);
  }
}

}  // namespace
}  // namespace dasr
