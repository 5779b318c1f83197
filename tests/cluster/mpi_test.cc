// Campaigns under Open MPI, as a cluster user runs them: `mpirun -n 3 dasr run` gives the rows of a
// one-thread run, stops early at the same trial, refuses bad input on every rank with exit code 2,
// and a job whose worker rank is killed resumes to the same rows. Every mpirun has a time limit.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "campaign/ledger.h"
#include "rare/subset_simulation.h"
#include "support/program.h"

namespace dasr {
namespace {

namespace fs = std::filesystem;
using testing::Dasr;
using testing::ReadAll;
using testing::Result;
using testing::RunCommand;
using testing::TestCampaign;
using testing::TestCampaignText;

const std::string kMpirun = "timeout 300 mpirun --allow-run-as-root --oversubscribe -n 3 ";

Result MpiDasr(const std::string& args) { return RunCommand(kMpirun + DASR_BINARY + " " + args); }

std::string Export(const fs::path& dir) {
  const Result r = Dasr("export " + dir.string() + " --output " + (dir / "rows.csv").string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return ReadAll(dir / "rows.csv");
}

// Every row and every retained series of two ledgers, equal.
void ExpectSameCampaign(const fs::path& a, const fs::path& b) {
  EXPECT_EQ(Export(a), Export(b));
  const Ledger la(a.string()), lb(b.string());
  ASSERT_EQ(la.SeriesTrials(), lb.SeriesTrials());
  for (std::int64_t t : la.SeriesTrials()) EXPECT_EQ(la.Series(t), lb.Series(t)) << "series of trial " << t;
  EXPECT_EQ(la.Manifest("stopped_at"), lb.Manifest("stopped_at"));
}

TEST(Mpi, ThreeRanksGiveTheRowsOfOneThread) {
  const fs::path mpi = testing::TempDir("mpi_rows"), one = testing::TempDir("mpi_rows_reference");
  const Result run = MpiDasr("run " + TestCampaign("small") + " --threads 1 --out " + mpi.string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("on 3 MPI ranks"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("trials computed per MPI rank: "), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("report: " + (mpi / "report" / "report.html").string()), std::string::npos) << run.output;
  ASSERT_EQ(Dasr("run " + TestCampaign("small") + " --threads 1 --no-report --out " + one.string()).exit_code, 0);
  ExpectSameCampaign(mpi, one);
  std::printf("measured: %s", run.output.substr(run.output.find("trials computed per MPI rank")).c_str());
}

TEST(Mpi, EarlyStopIsAtTheSameTrialAsOneThread) {
  const fs::path mpi = testing::TempDir("mpi_stop"), one = testing::TempDir("mpi_stop_reference");
  const Result run = MpiDasr("run " + TestCampaign("early_stop") + " --threads 1 --no-report --out " + mpi.string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("stopped early"), std::string::npos) << run.output;
  ASSERT_EQ(Dasr("run " + TestCampaign("early_stop") + " --threads 1 --no-report --out " + one.string()).exit_code, 0);
  ExpectSameCampaign(mpi, one);
}

TEST(Mpi, BadInputExitsWith2OnEveryRankWithoutHanging) {
  const fs::path dir = testing::TempDir("mpi_bad");
  fs::create_directories(dir);
  std::string text = TestCampaignText("small");
  text.replace(text.find("trials = 40"), 11, "trials = -4");
  std::ofstream(dir / "bad.toml") << text;
  const Result bad = MpiDasr("run " + (dir / "bad.toml").string() + " --out " + (dir / "out").string());
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_NE(bad.output.find("trials"), std::string::npos) << bad.output;
  EXPECT_FALSE(fs::exists(dir / "out"));
  // A ledger of another campaign: only rank 0 opens it; every rank must still stop.
  ASSERT_EQ(Dasr("run " + TestCampaign("failing") + " --no-report --out " + (dir / "other").string()).exit_code, 0);
  const Result other = MpiDasr("run " + TestCampaign("small") + " --out " + (dir / "other").string());
  EXPECT_EQ(other.exit_code, 2) << other.output;
  EXPECT_NE(other.output.find("holds another campaign"), std::string::npos) << other.output;
}

// Rank 0 judges the [verdict]; every rank exits with its code (each rank's shell says which).
TEST(Mpi, ARefutedVerdictExitsWith1OnEveryRank) {
  const fs::path dir = testing::TempDir("mpi_verdict");
  fs::create_directories(dir);
  std::string text = TestCampaignText("failing");  // about half its trials fail
  text.replace(text.find("seed = 11"), 9, "seed = 11\n\n[verdict]\nat_least = 0.9");
  std::ofstream(dir / "failing.toml") << text;
  const std::string each_rank = "sh -c '" + std::string(DASR_BINARY) +
                                " \"$@\"; code=$?; echo \"rank $OMPI_COMM_WORLD_RANK exited $code\"; exit $code' sh ";
  // mpirun would end the other ranks as soon as one exits non-zero (before their shells speak):
  // not here. (Its own exit code is then 0; by default it is the first non-zero code.)
  const std::string mpirun = kMpirun + "--mca orte_abort_on_non_zero_status 0 ";
  const Result run = RunCommand(mpirun + each_rank + "run " + (dir / "failing.toml").string() + " --threads 1 --no-report --out " +
                                (dir / "out").string());
  EXPECT_NE(run.output.find("REFUTED"), std::string::npos) << run.output;
  EXPECT_EQ(run.output.find("verdict:"), run.output.rfind("verdict:")) << "printed by rank 0 only:\n" << run.output;
  for (int rank = 0; rank < 3; ++rank) {
    EXPECT_NE(run.output.find("rank " + std::to_string(rank) + " exited 1"), std::string::npos) << run.output;
  }
}

// The pid of rank `rank` of the job writing to `out`, or -1.
pid_t RankPid(int rank, const std::string& out) {
  for (const auto& entry : fs::directory_iterator("/proc")) {
    const std::string name = entry.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::string cmdline = ReadAll(entry.path() / "cmdline"), environ = ReadAll(entry.path() / "environ");
    for (char& c : cmdline) c = c == '\0' ? ' ' : c;
    const std::string tag = "OMPI_COMM_WORLD_RANK=" + std::to_string(rank) + '\0';
    if (cmdline.find(out) != std::string::npos && cmdline.find("mpirun") == std::string::npos &&
        environ.find(tag) != std::string::npos) {
      return static_cast<pid_t>(std::stol(name));
    }
  }
  return -1;
}

TEST(Mpi, AJobWhoseRankIsKilledResumesToTheRowsOfAnUninterruptedRun) {
  // The default campaign: 64 S1 trials, about 8 s on 3 ranks sharing 2 cores.
  const fs::path killed = testing::TempDir("mpi_killed"), whole = testing::TempDir("mpi_whole");
  const std::string campaign = testing::KillableCampaign();
  const std::string command = kMpirun + DASR_BINARY + " run " + campaign + " --threads 1 --no-report --out " + killed.string();
  const pid_t job = fork();
  ASSERT_GE(job, 0);
  if (job == 0) {
    execl("/bin/sh", "sh", "-c", (command + " > " + (killed.string() + ".log") + " 2>&1").c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // Wait for some committed rows, then SIGKILL rank 1.
  pid_t victim = -1;
  std::int64_t rows_before_kill = 0;
  for (int i = 0; i < 1200 && victim < 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (!fs::exists(killed / Ledger::kFileName)) continue;
    try {
      rows_before_kill = static_cast<std::int64_t>(Ledger(killed.string()).DoneTrials().size());
    } catch (const std::exception&) {
      continue;  // being created
    }
    if (rows_before_kill >= 8) victim = RankPid(1, killed.string());
  }
  ASSERT_GT(victim, 0) << "rank 1 not found";
  ASSERT_EQ(kill(victim, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(waitpid(job, &status, 0), job);
  EXPECT_FALSE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "the job should fail when a rank dies";
  const std::int64_t rows_after_kill = static_cast<std::int64_t>(Ledger(killed.string()).DoneTrials().size());
  EXPECT_GE(rows_after_kill, rows_before_kill);
  EXPECT_LT(rows_after_kill, 64) << "the job finished before the kill: the test proved nothing";

  // The same command again resumes: only the missing trials run.
  const Result resumed = RunCommand(command);
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  EXPECT_NE(resumed.output.find("(" + std::to_string(64 - rows_after_kill) + " this run"), std::string::npos) << resumed.output;
  ASSERT_EQ(Dasr("run " + campaign + " --threads 1 --no-report --out " + whole.string()).exit_code, 0);
  ExpectSameCampaign(killed, whole);
  std::printf("measured: killed rank 1 with %lld rows committed (%lld when the job ended); resumed %lld trials\n",
              static_cast<long long>(rows_before_kill), static_cast<long long>(rows_after_kill),
              static_cast<long long>(64 - rows_after_kill));
}

// Subset simulation and importance sampling (issue 17) on three ranks: the points are dealt round-robin, rank 0 commits every
// row, and the rows and their places in the algorithm are those of one thread.
TEST(Mpi, SubsetSimulationOnThreeRanksGivesTheRowsOfOneThread) {
  // importance_small: subset simulation's levels, then importance sampling's points.
  const fs::path mpi = testing::TempDir("mpi_subset"), one = testing::TempDir("mpi_subset_reference");
  const Result run = MpiDasr("run " + TestCampaign("importance_small") + " --threads 1 --no-report --out " + mpi.string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("on 3 MPI ranks"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("trials computed per MPI rank: "), std::string::npos) << run.output;
  ASSERT_EQ(Dasr("run " + TestCampaign("importance_small") + " --threads 1 --no-report --out " + one.string()).exit_code, 0);
  EXPECT_EQ(Export(mpi), Export(one));
  EXPECT_NE(run.output.find("importance sampling from 1 mixture components"), std::string::npos) << run.output;
  const Ledger a(mpi.string()), b(one.string());
  const std::vector<SubsetPoint> pa = a.SubsetPoints(), pb = b.SubsetPoints();
  ASSERT_EQ(pa.size(), pb.size());
  ASSERT_FALSE(pa.empty());
  for (std::size_t i = 0; i < pa.size(); ++i) {
    EXPECT_EQ(pa[i].index, pb[i].index);
    EXPECT_EQ(pa[i].level, pb[i].level);
    EXPECT_EQ(pa[i].chain, pb[i].chain);
    EXPECT_EQ(pa[i].step, pb[i].step);
    EXPECT_EQ(pa[i].parent, pb[i].parent);
  }
  std::printf("measured: %s", run.output.substr(run.output.find("trials computed per MPI rank")).c_str());
}

// A search (issue 18) on three ranks: every rank runs the same optimiser, each generation's points are dealt
// round-robin, rank 0 commits every row: the rows, their generations and the counterexample are one process's.
TEST(Mpi, ASearchOnThreeRanksGivesTheRowsOfOneProcess) {
  const fs::path mpi = testing::TempDir("mpi_falsify"), one = testing::TempDir("mpi_falsify_reference");
  const std::string args = "falsify " + TestCampaign("falsify_small") + " --budget 60 --no-stop-at-violation --threads 1 --out ";
  const Result run = RunCommand(kMpirun + "--mca orte_abort_on_non_zero_status 0 " + DASR_BINARY + " " + args + mpi.string());
  EXPECT_NE(run.output.find("violated within 60 evaluations"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("trials computed per MPI rank: "), std::string::npos) << run.output;
  const Result reference = Dasr(args + one.string());
  EXPECT_EQ(reference.exit_code, 1) << reference.output;
  EXPECT_EQ(Export(mpi), Export(one));
  const Ledger a(mpi.string()), b(one.string());
  const std::vector<SubsetPoint> pa = a.SubsetPoints(), pb = b.SubsetPoints();
  ASSERT_EQ(pa.size(), 60u);
  ASSERT_EQ(pa.size(), pb.size());
  for (std::size_t i = 0; i < pa.size(); ++i) EXPECT_TRUE(pa[i].index == pb[i].index && pa[i].level == pb[i].level && pa[i].chain == pb[i].chain);
  const auto found = [](const std::string& out) { return out.substr(std::min(out.size(), out.find("falsification of "))); };
  EXPECT_EQ(found(run.output).substr(0, found(run.output).find("replay:")), found(reference.output).substr(0, found(reference.output).find("replay:")));
}

}  // namespace
}  // namespace dasr
