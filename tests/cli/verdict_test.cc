// `dasr run` as a CI gate: the exit code of a campaign's [verdict] (0 proved, 1 refuted or not proved,
// 2 bad input), the line per criterion, and the --junit file read back by a real consumer (Python's
// xml.etree, tests/cli/junit_check.py) against the JUnit schema's required structure.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "support/program.h"

namespace {

using dasr::testing::Dasr;
using dasr::testing::ReadAll;
using dasr::testing::Result;
using dasr::testing::RunCommand;
using dasr::testing::TempDir;

const std::string kAllName = "all (the trial passes) in >= 90% of trials at 90% confidence";
const std::string kMomentumName = "momentum_residual < 1e-9 in >= 90% of trials at 90% confidence";

// The test campaign `name` with `from` replaced by `to` (once), written into a fresh folder of the
// test's own, with its scenario ("../X.toml", in tests/data) named by absolute path.
std::filesystem::path WriteCampaign(const std::string& test, const std::string& name, const std::string& from = "",
                                    const std::string& to = "") {
  std::string text = ReadAll(dasr::testing::TestCampaign(name));
  text.replace(text.find("\"../"), 4, "\"" + std::string(DASR_SOURCE_DIR) + "/tests/data/");
  if (!from.empty()) {
    const std::size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
  }
  const std::filesystem::path dir = TempDir("verdict_" + test);
  std::filesystem::create_directories(dir);
  const std::filesystem::path path = dir / (name + ".toml");
  std::ofstream(path) << text;
  return path;
}

// What junit_check.py read from `junit` (and from the CSV `csv`, if given); fails the test if the
// file is not JUnit as the schema demands it.
nlohmann::json ReadJunit(const std::filesystem::path& junit, const std::filesystem::path& csv = {}) {
  const Result read = RunCommand("python3 " + std::string(DASR_SOURCE_DIR) + "/tests/cli/junit_check.py " + junit.string() +
                                 (csv.empty() ? "" : " " + csv.string()));
  EXPECT_EQ(read.exit_code, 0) << read.output;
  if (read.exit_code != 0) return nlohmann::json::object();
  return nlohmann::json::parse(read.output);
}

std::string Percent(double x) { return fmt::format("{:.2f}%", 100 * x); }

// The one-sided upper Clopper-Pearson bound of k of n at `confidence` from its definition: the p at
// which P(Binomial(n, p) <= k) = 1 - confidence, by bisection on the binomial sum.
double UpperBoundByBisection(int k, int n, double confidence) {
  auto cdf = [&](double p) {
    double sum = 0;
    for (int i = 0; i <= k; ++i) sum += std::tgamma(n + 1.0) / (std::tgamma(i + 1.0) * std::tgamma(n - i + 1.0)) * std::pow(p, i) * std::pow(1 - p, n - i);
    return sum;
  };
  double lo = 0, hi = 1;
  for (int step = 0; step < 100; ++step) (cdf(0.5 * (lo + hi)) > 1 - confidence ? lo : hi) = 0.5 * (lo + hi);
  return 0.5 * (lo + hi);
}

TEST(Verdict, ProvedCriteriaExitZeroWithALineEachAndAPassingJunitFile) {
  const std::filesystem::path campaign = WriteCampaign("proved", "verdict");
  const std::filesystem::path out = campaign.parent_path() / "run", junit = campaign.parent_path() / "verdict.xml";
  const Result run = Dasr("run " + campaign.string() + " --no-report --threads 2 --out " + out.string() + " --junit " + junit.string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  // 30 of 30: the one-sided lower bound at 90% is (1 - 0.9)^(1/30), the closed form.
  const std::string bound = Percent(std::pow(0.1, 1.0 / 30));
  EXPECT_EQ(bound, "92.61%");
  EXPECT_NE(run.output.find("verdict: " + kAllName + ": PROVED — 30/30 passed, lower bound " + bound + " >= 90%"),
            std::string::npos) << run.output;
  EXPECT_NE(run.output.find("verdict: " + kMomentumName + ": PROVED — 30/30 met, lower bound " + bound + " >= 90%"),
            std::string::npos) << run.output;
  const nlohmann::json j = ReadJunit(junit);
  EXPECT_EQ(j["name"], "dasr.verdict");
  EXPECT_EQ(j["tests"], 2);
  EXPECT_EQ(j["failures"], 0);
  ASSERT_EQ(j["cases"].size(), 2u);
  EXPECT_EQ(j["cases"][0]["name"], kAllName);
  EXPECT_EQ(j["cases"][1]["name"], kMomentumName);
  EXPECT_EQ(j["cases"][0]["classname"], "dasr.verdict.verdict");
  EXPECT_NE(j["system_out"].get<std::string>().find("PROVED"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(junit.string() + ".tmp"));  // written atomically: no temporary left
}

TEST(Verdict, NotProvedAfterTheTrialsExitsOneSayingHowManyMorePassingTrialsItNeeds) {
  const std::filesystem::path campaign = WriteCampaign("not_proved", "verdict", "[[verdict]]\nat_least = 0.9", "[[verdict]]\nat_least = 0.99");
  const std::filesystem::path out = campaign.parent_path() / "run", junit = campaign.parent_path() / "verdict.xml";
  const Result run = Dasr("run " + campaign.string() + " --no-report --threads 2 --out " + out.string() + " --junit " + junit.string());
  EXPECT_EQ(run.exit_code, 1) << run.output;
  // 30 passes, and "99% at 90%" needs ceil(ln 0.1 / ln 0.99) = 230 failure-free trials: 200 more.
  const std::string name = "all (the trial passes) in >= 99% of trials at 90% confidence";
  EXPECT_NE(run.output.find("verdict: " + name + ": NOT PROVED — 30/30 passed, lower bound 92.61% < 99% (upper bound 100.00%): "
                            "needs 200 more passing trials"),
            std::string::npos) << run.output;
  EXPECT_NE(run.output.find("verdict: " + kMomentumName + ": PROVED"), std::string::npos) << run.output;
  const nlohmann::json j = ReadJunit(junit);
  EXPECT_EQ(j["tests"], 2);
  EXPECT_EQ(j["failures"], 1);
  ASSERT_EQ(j["cases"].size(), 2u);
  EXPECT_EQ(j["cases"][0]["name"], name);
  EXPECT_EQ(j["cases"][0]["failure"]["type"], "NOT PROVED");
  EXPECT_FALSE(j["cases"][1].contains("failure"));
}

// failing.toml: about half its 10 trials sample a negative base mass (numerical failures). Each
// failing trial is a testcase whose failure carries the row's outcome and detail, as `dasr export`
// has them, and a replay command that works.
TEST(Verdict, RefutedCriterionExitsOneAndEveryFailingTrialIsATestCaseWithItsReplayCommand) {
  const std::filesystem::path campaign = WriteCampaign("refuted", "failing", "seed = 11", "seed = 11\n\n[verdict]\nat_least = 0.9");
  const std::filesystem::path out = campaign.parent_path() / "run", junit = campaign.parent_path() / "failing.xml";
  const Result run = Dasr("run " + campaign.string() + " --no-report --threads 2 --out " + out.string() + " --junit " + junit.string());
  EXPECT_EQ(run.exit_code, 1) << run.output;
  const std::filesystem::path csv = campaign.parent_path() / "trials.csv";
  ASSERT_EQ(Dasr("export " + out.string() + " --output " + csv.string()).exit_code, 0);
  const nlohmann::json j = ReadJunit(junit, csv);
  std::vector<nlohmann::json> failing;
  for (const nlohmann::json& row : j["rows"]) {
    if (row["outcome"] != "pass") failing.push_back(row);
  }
  ASSERT_EQ(j["rows"].size(), 10u);
  ASSERT_GT(failing.size(), 2u);  // enough failures to refute 90%
  const int passed = 10 - static_cast<int>(failing.size());
  EXPECT_NE(run.output.find(fmt::format("verdict: all (the trial passes) in >= 90% of trials at 90% confidence: REFUTED — {}/10 "
                                        "passed, upper bound {} < 90%",
                                        passed, Percent(UpperBoundByBisection(passed, 10, 0.9)))),
            std::string::npos) << run.output;

  EXPECT_EQ(j["tests"], 1 + failing.size());
  EXPECT_EQ(j["failures"], 1 + failing.size());
  ASSERT_EQ(j["cases"].size(), 1 + failing.size());
  EXPECT_EQ(j["cases"][0]["failure"]["type"], "REFUTED");
  const std::string dir = std::filesystem::absolute(out).lexically_normal().string();
  for (std::size_t i = 0; i < failing.size(); ++i) {
    const nlohmann::json& c = j["cases"][i + 1];
    const std::string trial = std::to_string(failing[i]["trial"].get<int>());
    EXPECT_EQ(c["name"], "trial " + trial);
    EXPECT_EQ(c["classname"], "dasr.failing.trials");
    EXPECT_EQ(c["failure"]["type"], failing[i]["outcome"]);
    // Outcome and detail as the ledger has them; the inputs' JSON quotes and the criteria's '<' and
    // '>=' are escaped in the file and read back as written.
    EXPECT_EQ(c["failure"]["message"], failing[i]["outcome"].get<std::string>() + ": " + failing[i]["detail"].get<std::string>());
    const std::string text = c["failure"]["text"];
    const std::string replay = "replay: " + std::string(DASR_BINARY) + " replay " + dir + " " + trial;
    ASSERT_NE(text.find(replay + "\n"), std::string::npos) << text;
    if (i == 0) {  // the command, pasted as it is, reruns that trial and finds the stored row
      const Result again = RunCommand(replay.substr(std::string("replay: ").size()) + " --output " +
                                      (campaign.parent_path() / "replay.csv").string());
      EXPECT_EQ(again.exit_code, 0) << again.output;
      EXPECT_NE(again.output.find("trial " + trial + ": numerical_failure"), std::string::npos) << again.output;
    }
  }
}

TEST(Verdict, WithoutAVerdictFailingTrialsStillExitZeroAndJunitListsThem) {
  const std::filesystem::path campaign = WriteCampaign("none", "failing");
  const std::filesystem::path out = campaign.parent_path() / "run", junit = campaign.parent_path() / "failing.xml";
  const Result run = Dasr("run " + campaign.string() + " --no-report --threads 2 --out " + out.string() + " --junit " + junit.string());
  EXPECT_EQ(run.exit_code, 0) << run.output;
  EXPECT_EQ(run.output.find("verdict:"), std::string::npos) << run.output;
  const nlohmann::json j = ReadJunit(junit);
  EXPECT_GT(j["tests"].get<int>(), 0);
  EXPECT_EQ(j["tests"], j["failures"]);  // only the failing trials
  // And without --junit, no verdict: the exit code of today.
  EXPECT_EQ(Dasr("run " + campaign.string() + " --no-report --out " + out.string()).exit_code, 0);
}

TEST(Verdict, BadVerdictValuesExitTwoNamingFileKeyAndValueAndWriteNothing) {
  struct Case {
    std::string from, to;
    std::vector<std::string> expected;
  };
  const std::vector<Case> cases = {
      {"[[verdict]]\nat_least = 0.9", "[[verdict]]\nat_least = 1.5", {"verdict[0].at_least", "must be below 1", "1.5"}},
      {"[[verdict]]\nat_least = 0.9", "[[verdict]]\nat_least = 0", {"verdict[0].at_least", "must be > 0", "(got 0)"}},
      {"confidence = 0.9", "confidence = 1.0", {"verdict[1].confidence", "must be below 1", "1.0"}},
      {"[[verdict]]\nat_least = 0.9", "[[verdict]]\nrequirement = \"speed < 2\"\nat_least = 0.9", {"verdict[0].requirement", "no metric 'speed'"}},
      {"[[verdict]]\nat_least = 0.9", "[[verdict]]\nrequirement = \"most\"\nat_least = 0.9", {"verdict[0].requirement", "'most'"}},
      {"[[verdict]]\nat_least = 0.9", "[[verdict]]\nat_least = 0.9\nat_most = 1", {"verdict[0].at_most", "unknown key"}},
      {"[[verdict]]\nat_least = 0.9", "[[verdict]]\nconfidence = 0.9", {"verdict[0].at_least", "missing required key"}},
      {"[[verdict]]\nrequirement = \"momentum", "[[verdict]]\nrequirement = \"all\"\n[[verdict]]\nrequirement = \"momentum",
       {"verdict[1].requirement", "another verdict judges 'all'"}},
      {"confidence = 0.9", "confidence = 0.9\n\n[sampling]\ndesign = \"sobol\"", {"sampling.design", "independent trials", "random"}},
  };
  for (const Case& c : cases) {
    const std::filesystem::path campaign = WriteCampaign("bad", "verdict", c.from, c.to);
    const std::filesystem::path out = campaign.parent_path() / "run";
    const Result run = Dasr("run " + campaign.string() + " --no-report --out " + out.string() + " --junit " +
                            (campaign.parent_path() / "v.xml").string());
    EXPECT_EQ(run.exit_code, 2) << c.to << "\n" << run.output;
    EXPECT_NE(run.output.find(campaign.string() + ":"), std::string::npos) << run.output;
    for (const std::string& s : c.expected) EXPECT_NE(run.output.find(s), std::string::npos) << "'" << s << "' not in: " << run.output;
    EXPECT_FALSE(std::filesystem::exists(out)) << c.to;
    EXPECT_FALSE(std::filesystem::exists(campaign.parent_path() / "v.xml")) << c.to;
  }
}

TEST(Verdict, AJunitFileForAShardOrOneThatCannotBeWrittenExitsTwo) {
  const std::filesystem::path campaign = WriteCampaign("bad_junit", "verdict");
  const std::filesystem::path out = campaign.parent_path() / "run";
  const Result shard = Dasr("run " + campaign.string() + " --no-report --shard 0/2 --out " + out.string() + " --junit v.xml");
  EXPECT_EQ(shard.exit_code, 2) << shard.output;
  EXPECT_NE(shard.output.find("--junit judges a whole campaign, not a shard"), std::string::npos) << shard.output;
  EXPECT_FALSE(std::filesystem::exists(out));
  const Result unwritable = Dasr("run " + campaign.string() + " --no-report --out " + out.string() + " --junit /nonexistent/dir/v.xml");
  EXPECT_EQ(unwritable.exit_code, 2) << unwritable.output;
  EXPECT_NE(unwritable.output.find("/nonexistent/dir/v.xml: cannot write file"), std::string::npos) << unwritable.output;
}

TEST(Verdict, ADryRunSaysEachCriterionAndTheTrialsItNeeds) {
  const Result r = Dasr("run " + dasr::testing::TestCampaign("verdict") + " --dry-run");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // 0.9^n <= 0.1 first at n = 22 (0.9^21 = 0.109, 0.9^22 = 0.098).
  EXPECT_NE(r.output.find("verdict: all (the trial passes) in >= 90% of trials at 90% confidence (provable with no failure "
                          "once 22 trials ran)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("verdict: momentum_residual < 1e-9 in >= 90%"), std::string::npos) << r.output;
}

TEST(Verdict, AChangedVerdictIsAnotherCampaign) {
  const std::filesystem::path campaign = WriteCampaign("changed", "verdict");
  const std::filesystem::path out = campaign.parent_path() / "run";
  ASSERT_EQ(Dasr("run " + campaign.string() + " --no-report --out " + out.string()).exit_code, 0);
  std::string text = ReadAll(campaign);
  text.replace(text.find("at_least = 0.9\n"), 15, "at_least = 0.5\n");
  std::ofstream(campaign) << text;
  const Result rerun = Dasr("run " + campaign.string() + " --no-report --out " + out.string());
  EXPECT_EQ(rerun.exit_code, 2) << rerun.output;
  EXPECT_NE(rerun.output.find("--fresh"), std::string::npos) << rerun.output;
}

// The CI gate as the README shows it: the shipped quick campaign, proved, with its JUnit file.
TEST(Verdict, CheckRunsTheShippedQuickCampaignAndProvesItsVerdict) {
  const std::filesystem::path dir = TempDir("verdict_check");
  const std::filesystem::path junit = dir.string() + ".xml";
#ifdef DASR_SANITIZED
  // A 20-s S1 trial takes about 4 s under the sanitizers: there, the same command on the 30 half-second
  // trials of verdict.toml (dasr check CAMPAIGN).
  const std::string campaign = " " + dasr::testing::TestCampaign("verdict"), ran = "campaign verdict: 30 trials";
  const std::string first = "verdict: all (the trial passes) in >= 90% of trials at 90% confidence: PROVED — 30/30 passed";
  const std::string second = "verdict: momentum_residual < 1e-9 in >= 90% of trials at 90% confidence: PROVED";
#else
  const std::string campaign, ran = "campaign ci_quick: 64 trials of scenario S1";
  const std::string first = "verdict: all (the trial passes) in >= 95% of trials at 90% confidence: PROVED — 64/64 passed";
  const std::string second = "verdict: final_position_error_m < 1e-6 in >= 95% of trials at 90% confidence: PROVED";
#endif
  const Result run = Dasr("check" + campaign + " --no-report --threads 2 --out " + dir.string() + " --junit " + junit.string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find(ran), std::string::npos) << run.output;
  EXPECT_NE(run.output.find(first), std::string::npos) << run.output;
  EXPECT_NE(run.output.find(second), std::string::npos) << run.output;
  const nlohmann::json j = ReadJunit(junit);
  EXPECT_EQ(j["tests"], 2);
  EXPECT_EQ(j["failures"], 0);
  std::filesystem::remove(junit);
}

}  // namespace
