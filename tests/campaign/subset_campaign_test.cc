// Subset simulation as a campaign (issue 17): the [estimator] keys and their errors, every evaluated
// point a ledger row with its place in the algorithm, the same rows for 1 and 2 threads, and a run
// killed at any moment (here: rows lost from anywhere, and a real SIGKILL of the program) resuming to
// the rows of an uninterrupted one.
#include <gtest/gtest.h>

#include <SQLiteCpp/SQLiteCpp.h>
#include <signal.h>
#include <sys/wait.h>

#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>

#include "campaign/campaign.h"
#include "campaign/ledger.h"
#include "campaign/run_subset.h"
#include "support/input_error_matcher.h"
#include "support/kill_at.h"
#include "support/program.h"

namespace dasr {
namespace {

using testing::Dasr;
using testing::ReadAll;
using testing::Result;
using testing::TempDir;

const std::string kSource = testing::TestCampaign("subset_small");

// The test campaign's text with `samples_per_level` and its scenario named by absolute path.
std::string CampaignText(int samples_per_level) {
  std::string text = ReadAll(kSource);
  const auto replace = [&](const std::string& from, const std::string& to) { text.replace(text.find(from), from.size(), to); };
  replace("\"../half_second_S1.toml\"", "\"" + std::string(DASR_SOURCE_DIR) + "/tests/data/half_second_S1.toml\"");
  replace("samples_per_level = 100", "samples_per_level = " + std::to_string(samples_per_level));
  return text;
}

SubsetCampaignSummary RunInto(const Campaign& c, const std::string& dir, int threads) {
  CampaignRunOptions options;
  options.out_dir = dir;
  options.threads = threads;
  options.progress = false;
  return RunSubsetCampaign(c, options);
}

// Everything a ledger's rows say, with each row's place in the algorithm.
std::string Contents(const std::string& dir) {
  const Ledger ledger(dir);
  std::string text = ledger.ExportCsv();
  for (const SubsetPoint& p : ledger.SubsetPoints()) {
    text += std::to_string(p.index) + " " + std::to_string(p.level) + " " + std::to_string(p.chain) + " " +
            std::to_string(p.step) + " " + std::to_string(p.parent) + "\n";
  }
  return text;
}

TEST(SubsetCampaign, ReadsItsKeysAndNamesTheKeyOfEveryMistake) {
  const Campaign c = ParseCampaign(ReadAll(kSource), kSource);
  EXPECT_EQ(c.estimator.method, Estimator::Method::kSubset);
  EXPECT_EQ(c.estimator.requirement, 0);
  EXPECT_EQ(c.estimator.subset.samples_per_level, 100);
  EXPECT_EQ(c.trials, 100 + 3 * 90);  // every level's points: the most it may run
  EXPECT_EQ(c.estimator.subset.seed, c.seed);
  const std::vector<testing::MalformedCase> cases = {
      {"trials given", "seed = 20261218", "seed = 20261218\ntrials = 50", {"trials", "subset simulation sets its own trials"}},
      {"p0 not 1/k", "p0 = 0.1", "p0 = 0.3", {"estimator.p0", "whole number", "0.3"}},
      {"chains not whole", "samples_per_level = 100", "samples_per_level = 105", {"estimator.samples_per_level", "whole number of chains", "105"}},
      {"unknown requirement", "requirement = \"max_base_position_error_m < 9.5e-12\"", "requirement = \"steps < 3\"",
       {"estimator.requirement", "one of the campaign's requirements", "steps < 3"}},
      {"unknown method", "method = \"subset\"", "method = \"subsets\"", {"estimator.method", "subsets"}},
      {"retention", "[estimator]", "[retention]\nfailures = true\n\n[estimator]", {"retention", "keeps no time series"}},
      {"verdict", "[estimator]", "[verdict]\nat_least = 0.9\n\n[estimator]", {"verdict", "independent trials"}},
      {"sobol", "[estimator]", "[sampling]\ndesign = \"sobol\"\n\n[estimator]", {"sampling.design", "first level is plain Monte Carlo"}},
      {"unknown key", "max_levels = 4", "max_levels = 4\nlevels = 3", {"estimator.levels"}},
      {"importance key", "max_levels = 4", "max_levels = 4\ncomponents = 3", {"estimator.components", "method = \"importance\""}},
  };
  for (const testing::MalformedCase& m : cases) {
    testing::ExpectInputError([&] { ParseCampaign(testing::EditOnce(ReadAll(kSource), m), kSource); }, m.name, kSource, m.expected);
  }
}

TEST(SubsetCampaign, EveryPointIsARowAndThreadsAndLostRowsChangeNothing) {
  const Campaign c = ParseCampaign(CampaignText(100), kSource);
  const std::string one = TempDir("subset_one").string(), two = TempDir("subset_two").string(), cut = TempDir("subset_cut").string();
  const SubsetCampaignSummary a = RunInto(c, one, 1);
  ASSERT_EQ(a.estimate.status, "converged");
  std::printf("measured: p = %.4g, cov %.3f from %lld trials in %zu levels\n", a.estimate.probability, a.estimate.cov,
              static_cast<long long>(a.estimate.evaluations), a.estimate.levels.size());
  EXPECT_EQ(a.run.recorded, a.estimate.evaluations);  // every evaluated point is a row
  EXPECT_EQ(a.run.ran, a.run.recorded);
  EXPECT_GE(a.estimate.levels.size(), 2u);
  EXPECT_GT(a.estimate.probability, 0.0);
  const SubsetCampaignSummary b = RunInto(c, two, 2);
  EXPECT_EQ(Contents(one), Contents(two));
  EXPECT_EQ(b.estimate.probability, a.estimate.probability);

  // The estimate from the stored rows alone is the run's.
  {
    const Ledger ledger(one);
    const SubsetSummary stored = StoredSubsetEstimate(c, ledger);
    EXPECT_EQ(stored.probability, a.estimate.probability);
    EXPECT_EQ(stored.failures, a.estimate.failures);
    const std::string csv = ledger.ExportCsv();
    EXPECT_NE(csv.substr(0, csv.find('\n')).find(",level,chain,step,parent"), std::string::npos);  // dasr export carries the places
    const std::vector<SubsetPoint> places = ledger.SubsetPoints();
    ASSERT_EQ(static_cast<std::int64_t>(places.size()), a.run.recorded);
    for (const SubsetPoint& p : places) {
      if (p.level == 0) {
        EXPECT_EQ(p.parent, -1);
      } else {
        EXPECT_LT(p.parent, p.index);
      }
    }
  }

  // A kill loses the rows in flight, anywhere in a batch: drop every 7th row and the last third, then resume.
  std::filesystem::create_directories(cut);
  std::filesystem::copy_file(std::filesystem::path(one) / Ledger::kFileName, std::filesystem::path(cut) / Ledger::kFileName);
  {
    SQLite::Database db((std::filesystem::path(cut) / Ledger::kFileName).string(), SQLite::OPEN_READWRITE);
    const std::string where = "trial % 7 = 3 OR trial > " + std::to_string(2 * a.run.recorded / 3);
    db.exec("DELETE FROM trials WHERE " + where);
    db.exec("DELETE FROM estimator_points WHERE " + where);
  }
  {
    const Ledger partial(cut);
    EXPECT_EQ(StoredSubsetEstimate(c, partial).status, "incomplete");
  }
  const SubsetCampaignSummary resumed = RunInto(c, cut, 2);
  EXPECT_GT(resumed.run.ran, 0);
  EXPECT_LT(resumed.run.ran, a.run.recorded);
  EXPECT_EQ(Contents(cut), Contents(one));
  EXPECT_EQ(resumed.estimate.probability, a.estimate.probability);
}

TEST(SubsetCampaign, AKilledRunResumesToTheRowsOfAnUninterruptedOne) {
#ifdef DASR_SANITIZED
  const int samples = 100;  // a trial is about 30 times slower
#else
  const int samples = 500;
#endif
  const std::filesystem::path killed = TempDir("subset_killed"), whole = TempDir("subset_whole");
  std::filesystem::create_directories(killed);
  const std::string file = (killed.parent_path() / (killed.filename().string() + ".toml")).string();
  std::ofstream(file) << CampaignText(samples);
  // Killed three times: inside level 0, inside level 1's chains, and at a moment drawn at random
  // (seeded by the clock, printed) further on; each time rerun from where it was.
  std::srand(static_cast<unsigned>(std::time(nullptr)));
  const int random_moment = samples + samples * 9 / 10 + std::rand() % (samples * 6 / 10);  // of the 2.8 N in all
  for (const int moment : {samples / 2, samples + samples / 5, random_moment}) {
    ASSERT_TRUE(testing::KillAtRows({"run", file, "--threads", "2", "--no-report", "--out", killed.string()}, killed, moment))
        << "the run finished before it could be killed at " << moment << " rows";
  }
  const Result resumed = Dasr("run " + file + " --threads 2 --out " + killed.string());
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  const Result uninterrupted = Dasr("run " + file + " --threads 1 --out " + whole.string());
  ASSERT_EQ(uninterrupted.exit_code, 0) << uninterrupted.output;
  EXPECT_EQ(Contents(killed.string()), Contents(whole.string()));
  // The resumed run wrote the report, with its section on the estimate and the levels' figure.
  const std::string report = ReadAll(killed / "report" / "report.md");
  EXPECT_NE(report.find("## Failure probability by subset simulation"), std::string::npos) << report;
  EXPECT_NE(report.find("| most probable failure point sampled |"), std::string::npos) << report;
  EXPECT_NE(report.find("by subset simulation: 90% interval"), std::string::npos) << report;
  EXPECT_TRUE(std::filesystem::exists(killed / "report" / "figures" / "subset_levels.svg"));
  EXPECT_NE(ReadAll(killed / "report" / "report.html").find("<h2 id=\"rare\">"), std::string::npos);
  const Result stats = Dasr("stats " + killed.string());
  EXPECT_EQ(stats.exit_code, 0) << stats.output;
  EXPECT_NE(stats.output.find("subset simulation of P[not (max_base_position_error_m < 9.5e-12)]"), std::string::npos) << stats.output;
  EXPECT_NE(stats.output.find("most probable failure point sampled: trial "), std::string::npos) << stats.output;
  const Result json = Dasr("stats " + killed.string() + " --json");
  EXPECT_NE(json.output.find("\"monte_carlo_equivalent_trials\""), std::string::npos) << json.output;
  // Any row replays bit for bit from its stored point.
  const Result replay = Dasr("replay " + killed.string() + " " + std::to_string(samples + 3));
  EXPECT_EQ(replay.exit_code, 0) << replay.output;
  EXPECT_NE(replay.output.find("bit-for-bit identical"), std::string::npos) << replay.output;
  std::filesystem::remove(file);
}

TEST(SubsetCampaign, ImportanceSamplingFollowsAndItsRowsResumeAndDoNotDependOnThreads) {
  const std::string source = testing::TestCampaign("importance_small");
  const Campaign c = LoadCampaign(source);
  EXPECT_EQ(c.estimator.method, Estimator::Method::kImportance);
  EXPECT_EQ(c.trials, 370 + 300);
  EXPECT_EQ(c.estimator.importance.first_index, 370);
  const std::string one = TempDir("importance_one").string(), two = TempDir("importance_two").string(),
                    cut = TempDir("importance_cut").string();
  const SubsetCampaignSummary a = RunInto(c, one, 1);
  ASSERT_TRUE(a.importance.has_value());
  ASSERT_EQ(a.importance->status, "done");
  std::printf("measured: subset p = %.4g (cov %.3f), then importance sampling p = %.4g (cov %.3f, [%.4g, %.4g])\n",
              a.estimate.probability, a.estimate.cov, a.importance->probability, a.importance->cov, a.importance->lower,
              a.importance->upper);
  EXPECT_EQ(a.run.recorded, a.estimate.evaluations + 300);
  RunInto(c, two, 2);
  EXPECT_EQ(Contents(one), Contents(two));
  {
    const Ledger ledger(one);
    std::int64_t samples = 0;
    for (const SubsetPoint& p : ledger.SubsetPoints()) {
      if (p.level == -1) {
        ++samples;
        EXPECT_GE(p.index, 370);
      }
    }
    EXPECT_EQ(samples, 300);
    const std::optional<ImportanceSummary> stored = StoredImportanceEstimate(c, ledger, StoredSubsetEstimate(c, ledger));
    ASSERT_TRUE(stored.has_value());
    EXPECT_EQ(stored->probability, a.importance->probability);
  }
  // Rows lost from the importance samples and from a level: the resumed run ends with the same rows.
  std::filesystem::create_directories(cut);
  std::filesystem::copy_file(std::filesystem::path(one) / Ledger::kFileName, std::filesystem::path(cut) / Ledger::kFileName);
  {
    SQLite::Database db((std::filesystem::path(cut) / Ledger::kFileName).string(), SQLite::OPEN_READWRITE);
    for (const char* table : {"trials", "estimator_points"}) db.exec(std::string("DELETE FROM ") + table + " WHERE trial % 5 = 1 AND trial > 150");
  }
  const SubsetCampaignSummary resumed = RunInto(c, cut, 2);
  EXPECT_EQ(Contents(cut), Contents(one));
  EXPECT_EQ(resumed.importance->probability, a.importance->probability);
  const Result stats = Dasr("stats " + one);
  EXPECT_NE(stats.output.find("importance sampling from 1 mixture components"), std::string::npos) << stats.output;
  EXPECT_NE(Dasr("stats " + one + " --json").output.find("\"importance\": {"), std::string::npos);
}

TEST(SubsetCampaign, RefusesShards) {
  const Result shard = Dasr("run " + kSource + " --shard 0/2 --out " + TempDir("subset_shard").string());
  EXPECT_EQ(shard.exit_code, 2) << shard.output;
  EXPECT_NE(shard.output.find("levels depend on each other"), std::string::npos) << shard.output;
}

}  // namespace
}  // namespace dasr
