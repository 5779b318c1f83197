// The program against a user's slips and against other processes: plain messages with exit code 2
// for bad arguments and implausible numbers, one writer per campaign folder, campaigns read from
// folders the user cannot write, a merge that fails leaving its output as it was, and the time of
// killed runs counted. Each case is one that an earlier version got wrong (issue 15).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include <SQLiteCpp/SQLiteCpp.h>

#include "support/program.h"

namespace {

namespace fs = std::filesystem;
using dasr::testing::Dasr;
using dasr::testing::ReadAll;
using dasr::testing::Result;
using dasr::testing::TempDir;
using dasr::testing::TestCampaign;

bool Has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

std::string Source(const std::string& relative) { return std::string(DASR_SOURCE_DIR) + "/" + relative; }

// Writes `text` to `path` and returns the path.
std::string Write(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path) << text;
  return path.string();
}

// The paper robot's file with `from` replaced by `to`.
std::string EditedRobot(const fs::path& dir, const std::string& from, const std::string& to) {
  std::string text = ReadAll(Source("campaigns/robots/paper.toml"));
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
  return Write(dir / "robot.toml", text);
}

// half_second_S1 with its robot named by absolute path and `edit` appended to its first table.
std::string EditedScenario(const fs::path& dir, const std::string& from, const std::string& to) {
  std::string text = ReadAll(Source("tests/data/half_second_S1.toml"));
  const std::string robot = "\"../../campaigns/robots/paper.toml\"";
  text.replace(text.find(robot), robot.size(), "\"" + Source("campaigns/robots/paper.toml") + "\"");
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
  return Write(dir / "scenario.toml", text);
}

// Waits (at most 60 s) until `done` holds; false if it never did.
template <typename Condition>
bool WaitFor(Condition done) {
  for (int i = 0; i < 600; ++i) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return false;
}

// The manifest value `key` of DIR's ledger, read with SQL (not through dasr's Ledger).
std::string ManifestValue(const fs::path& dir, const std::string& key) {
  SQLite::Database db((dir / "campaign.sqlite").string(), SQLite::OPEN_READONLY);
  SQLite::Statement q(db, "SELECT value FROM manifest WHERE key = ?");
  q.bind(1, key);
  return q.executeStep() ? q.getColumn(0).getString() : "";
}

// The rows DIR's ledger holds; 0 while it is being created.
int Rows(const fs::path& dir) {
  try {
    SQLite::Database db((dir / "campaign.sqlite").string(), SQLite::OPEN_READONLY);
    return db.execAndGet("SELECT COUNT(*) FROM trials").getInt();
  } catch (const SQLite::Exception&) {
    return 0;
  }
}

// Kills `pid` and reaps it; whether it was still running.
bool Kill(pid_t pid) {
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFSIGNALED(status);
}

// Starts `dasr run` of the long_running campaign into `out` on one thread and waits for its first
// committed row; returns its pid (-1, the run killed, if no row came within a minute).
pid_t StartLongRun(const fs::path& out) {
  const pid_t pid = dasr::testing::StartDasr({"run", TestCampaign("long_running"), "--threads", "1", "--no-report", "--out", out.string()});
  if (WaitFor([&] { return Rows(out) > 0; })) return pid;
  Kill(pid);
  return -1;
}

TEST(Misuse, BadArgumentsGetThePlainMessageAPersonExpects) {
  const Result zero = Dasr("run --threads 0 --dry-run");
  EXPECT_EQ(zero.exit_code, 2);
  EXPECT_TRUE(Has(zero.output, "--threads: expected a whole number of threads from 1 to 4096 (got 0)")) << zero.output;
  const Result letters = Dasr("run --threads abc --dry-run");
  EXPECT_EQ(letters.exit_code, 2);
  EXPECT_TRUE(Has(letters.output, "(got abc)")) << letters.output;
  EXPECT_LT(letters.output.size(), 300u) << "a 309-digit range again? " << letters.output;

  for (const std::string shard : {"1/2/3", "2/2", "-1/2", "1/0", "a/b", "1/", "1 /2"}) {
    const Result r = Dasr("run --shard '" + shard + "' --dry-run");
    EXPECT_EQ(r.exit_code, 2) << shard << ": " << r.output;
    EXPECT_TRUE(Has(r.output, "--shard " + shard + ": expected i/n, two whole numbers with 0 <= i < n")) << r.output;
  }
  EXPECT_EQ(Dasr("run --shard 1/2 --dry-run").exit_code, 0);

  const Result unknown = Dasr("frobnicate");
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_TRUE(Has(unknown.output, "unknown command 'frobnicate'; the commands are run, ")) << unknown.output;
  const Result none = Dasr("");
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_TRUE(Has(none.output, "no command given; the commands are run, ")) << none.output;

  const fs::path folder = TempDir("misuse_folder");
  fs::create_directories(folder);
  for (const std::string command : {"robot", "scenario", "run"}) {
    const Result r = Dasr(command + " " + folder.string());
    EXPECT_EQ(r.exit_code, 2) << command;
    EXPECT_TRUE(Has(r.output, folder.string() + ": is a folder, not a file")) << command << ": " << r.output;
  }
}

TEST(Misuse, ImplausibleRobotNumbersAreRefusedNamingKeyAndValue) {
  const fs::path dir = TempDir("misuse_robot");
  const Result mass = Dasr("robot " + EditedRobot(dir, "mass_kg = 400.0", "mass_kg = 1e308"));
  EXPECT_EQ(mass.exit_code, 2);
  EXPECT_TRUE(Has(mass.output, "base.mass_kg: must be at most 1e+09 kg (got 1e+308)")) << mass.output;
  const Result length = Dasr("robot " + EditedRobot(dir, "b0_m = [0.4,", "b0_m = [4e3,"));
  EXPECT_EQ(length.exit_code, 2);
  EXPECT_TRUE(Has(length.output, "mission_arm.b0_m: must be at most 1000.0 m in every component (got [4000.0, 0.0, 0.4])")) << length.output;
  EXPECT_EQ(Dasr("robot " + Source("campaigns/robots/paper.toml")).exit_code, 0);
}

TEST(Misuse, ASeriesThatCannotFitInMemoryIsRefusedAtLoad) {
  const fs::path dir = TempDir("misuse_series");
  const std::string scenario = EditedScenario(dir, "horizon_s = 0.5", "horizon_s = 2000.0");
  const Result series = Dasr("scenario " + scenario + " --series " + (dir / "s.csv").string());
  EXPECT_EQ(series.exit_code, 2);
  EXPECT_TRUE(Has(series.output, "--series: " + scenario + " has 2000000 control periods (horizon_s 2000 / control_period_s 0.001)"))
      << series.output;
  EXPECT_FALSE(fs::exists(dir / "s.csv"));
  const std::string keeps = Write(dir / "keeps.toml", "name = \"k\"\nscenario = \"" + scenario + "\"\ntrials = 2\nseed = 1\n");
  const Result retained = Dasr("run " + keeps + " --dry-run");
  EXPECT_EQ(retained.exit_code, 2);
  EXPECT_TRUE(Has(retained.output, "[retention] keeps time series (failures = false keeps none)")) << retained.output;
  const std::string none = Write(dir / "none.toml", ReadAll(keeps) + "[retention]\nfailures = false\n");
  EXPECT_EQ(Dasr("run " + none + " --dry-run").exit_code, 0);

  // And the step count itself (1e-300 s periods once ran as 0 steps that "completed").
  const Result tiny = Dasr("scenario " + EditedScenario(dir, "control_period_s = 0.001", "control_period_s = 1e-300"));
  EXPECT_EQ(tiny.exit_code, 2);
  EXPECT_TRUE(Has(tiny.output, "horizon_s: must be at most 100000000 control periods")) << tiny.output;
}

TEST(Misuse, ASecondWriterOfAFolderIsRefusedNamingTheFirst) {
  // Once, a run started 2 s after another into the same folder ran beside it, computing trials twice.
  const fs::path out = TempDir("misuse_lock");
  const std::string campaign = TestCampaign("long_running");
  const pid_t first = StartLongRun(out);
  ASSERT_GT(first, 0) << "the first run recorded nothing";
  // (timeout: a second writer that is not refused would run the whole campaign)
  const Result second = dasr::testing::RunCommand("timeout 60 " + std::string(DASR_BINARY) + " run " + campaign +
                                                  " --threads 1 --no-report --out " + out.string());
  EXPECT_EQ(second.exit_code, 2);
  EXPECT_TRUE(Has(second.output, "another dasr run (pid " + std::to_string(first) + ") is writing " + out.string()))
      << second.output;
  const Result merge = Dasr("merge " + out.string() + " " + out.string());
  EXPECT_EQ(merge.exit_code, 2);
  EXPECT_TRUE(Has(merge.output, "another dasr run (pid " + std::to_string(first) + ")")) << merge.output;
  // Readers need no lock.
  const Result stats = Dasr("stats " + out.string());
  EXPECT_EQ(stats.exit_code, 0) << stats.output;
  ASSERT_TRUE(Kill(first)) << "the campaign ended before the test could see it running";
  // kill -9 leaves no stale lock: the campaign resumes (and stops again when killed).
  const pid_t resumed = dasr::testing::StartDasr({"run", campaign, "--threads", "1", "--no-report", "--out", out.string()});
  const int at_kill = Rows(out);
  EXPECT_TRUE(WaitFor([&] { return Rows(out) > at_kill; })) << "the resumed run recorded nothing";
  EXPECT_TRUE(Kill(resumed));
}

TEST(Misuse, AKilledRunsTimeIsCountedInRunSeconds) {
  // Once, run_seconds held only the time of runs that finished (1.6 s recorded against 13.7 s spent).
  const fs::path out = TempDir("misuse_time");
  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = StartLongRun(out);
  ASSERT_GT(pid, 0) << "the run recorded nothing";
  std::this_thread::sleep_for(std::chrono::seconds(3));
  ASSERT_TRUE(Kill(pid));
  const double spent = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const std::string recorded = ManifestValue(out, "run_seconds");
  ASSERT_FALSE(recorded.empty()) << "no run_seconds after a killed run";
  std::printf("measured: killed after %.2f s, run_seconds %s\n", spent, recorded.c_str());
  // Noted every second while rows are committed: at most about a second is lost.
  EXPECT_GT(std::stod(recorded), spent - 2.0);
  EXPECT_LE(std::stod(recorded), spent);
}

TEST(Misuse, ACampaignInAFolderTheUserCannotWriteIsRead) {
  // stats, export, report and fit once failed with "attempt to write a readonly database".
  const fs::path dir = TempDir("misuse_readonly"), run = dir / "run", writable = dir / "writable";
  ASSERT_EQ(Dasr("run " + TestCampaign("small") + " --no-report --out " + run.string()).exit_code, 0);
  fs::create_directories(writable);
  fs::permissions(writable, fs::perms::all);
  fs::permissions(dir, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec | fs::perms::others_read |
                           fs::perms::others_exec);
  // root writes anywhere: then the commands run as user nobody, who may read the folder but not write it.
  fs::permissions(run, fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read | fs::perms::group_exec |
                           fs::perms::others_read | fs::perms::others_exec);
  fs::permissions(run / "campaign.sqlite", fs::perms::owner_read | fs::perms::group_read | fs::perms::others_read);
  const std::string as_reader = geteuid() == 0 ? "setpriv --reuid=65534 --regid=65534 --clear-groups " : "";
  const auto before = ReadAll(run / "campaign.sqlite");
  const std::vector<std::string> commands = {
      "stats " + run.string(), "fit " + run.string(), "export " + run.string() + " --output " + (writable / "t.csv").string(),
      "report " + run.string() + " --out " + (writable / "report").string(),
      "replay " + run.string() + " 3 --output " + (writable / "r.csv").string()};
  for (const std::string& command : commands) {
    const Result r = dasr::testing::RunCommand(as_reader + DASR_BINARY + " " + command);
    EXPECT_EQ(r.exit_code, 0) << command << ": " << r.output;
    EXPECT_FALSE(Has(r.output, "attempt to write")) << command << ": " << r.output;
  }
  EXPECT_TRUE(Has(dasr::testing::RunCommand(as_reader + DASR_BINARY + " fit " + run.string()).output, "(not stored: "));
  EXPECT_EQ(ReadAll(run / "campaign.sqlite"), before);
  EXPECT_TRUE(fs::exists(writable / "t.csv") && fs::exists(writable / "report" / "report.html"));
  std::vector<std::string> files;
  for (const fs::directory_entry& e : fs::directory_iterator(run)) files.push_back(e.path().filename().string());
  std::sort(files.begin(), files.end());
  EXPECT_EQ(files, (std::vector<std::string>{".dasr.lock", "campaign.sqlite"}));
  fs::permissions(run, fs::perms::owner_all);
}

TEST(Misuse, AMergeThatRefusesAShardLeavesItsOutputAsItWas) {
  // Once, a rejected later shard left OUT holding the first shard's rows.
  const fs::path dir = TempDir("misuse_merge");
  const std::string campaign = TestCampaign("small");
  std::string other = dasr::testing::TestCampaignText("small");  // the same with another seed
  other.replace(other.find("seed = 7"), 8, "seed = 8");
  const fs::path s0 = dir / "s0", s1 = dir / "s1", foreign = dir / "foreign", out = dir / "out";
  ASSERT_EQ(Dasr("run " + campaign + " --shard 0/2 --no-report --out " + s0.string()).exit_code, 0);
  ASSERT_EQ(Dasr("run " + campaign + " --shard 1/2 --no-report --out " + s1.string()).exit_code, 0);
  const std::string foreign_campaign = Write(dir / "foreign.toml", other);
  ASSERT_EQ(Dasr("run " + foreign_campaign + " --shard 1/2 --no-report --out " + foreign.string()).exit_code, 0);

  const Result refused = Dasr("merge " + out.string() + " " + s0.string() + " " + foreign.string());
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_TRUE(Has(refused.output, "a shard of another campaign")) << refused.output;
  EXPECT_FALSE(fs::exists(out)) << "a refused merge into a new folder left it behind";

  ASSERT_EQ(Dasr("merge " + out.string() + " " + s0.string()).exit_code, 0);
  const std::string after_first = ReadAll(out / "campaign.sqlite");
  EXPECT_EQ(Rows(out), 20);
  const Result again = Dasr("merge " + out.string() + " " + s1.string() + " " + foreign.string());
  EXPECT_EQ(again.exit_code, 2);
  EXPECT_EQ(ReadAll(out / "campaign.sqlite"), after_first) << "a refused merge changed the existing ledger";
  EXPECT_FALSE(fs::exists(out / ".merging"));
  const Result rest = Dasr("merge " + out.string() + " " + s1.string());
  EXPECT_EQ(rest.exit_code, 0) << rest.output;
  EXPECT_TRUE(Has(rest.output, "40 of 40 trials")) << rest.output;
}

}  // namespace
