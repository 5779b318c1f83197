// The dasr program as a user runs it: exit codes and what it prints.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace {

struct Result {
  int exit_code;
  std::string output;  // stdout and stderr
};

Result Dasr(const std::string& args) {
  const std::string command = std::string(DASR_BINARY) + " " + args + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  EXPECT_NE(pipe, nullptr);
  std::string output;
  std::array<char, 4096> buffer;
  while (std::fgets(buffer.data(), buffer.size(), pipe) != nullptr) output += buffer.data();
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, output};
}

TEST(Cli, RunPrintsTheReferenceRobotSummaryBesideThePaper) {
  const Result run = Dasr("run");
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
  const std::filesystem::path path = std::filesystem::temp_directory_path() / "dasr_cli_bad_robot.toml";
  std::ifstream in(std::string(DASR_SOURCE_DIR) + "/campaigns/robots/paper.toml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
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
