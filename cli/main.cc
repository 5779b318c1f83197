// dasr — the command line. Each subcommand is a thin layer over the engine; input errors
// (InputError, bad command-line arguments) print one message and exit with code 2.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <string>

#include "common/input_error.h"
#include "robot/robot_file.h"
#include "robot/summary.h"

namespace {

constexpr int kExitInputError = 2;

int PrintRobot(const std::string& path) {
  if (path.empty()) {
    const dasr::Robot robot = dasr::DefaultRobot();
    std::fputs(dasr::FormatRobotSummary(robot, dasr::kDefaultRobotSource, /*paper_column=*/true).c_str(), stdout);
  } else {
    const dasr::Robot robot = dasr::LoadRobotFile(path);
    std::fputs(dasr::FormatRobotSummary(robot, path, /*paper_column=*/false).c_str(), stdout);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"dasr: Monte Carlo robustness and verification harness for a dual-arm free-floating space robot"};
  app.require_subcommand(1);

  CLI::App* run = app.add_subcommand(
      "run", "Run the main job on its built-in default (for now: the reference robot's summary)");
  std::string robot_path;
  CLI::App* robot = app.add_subcommand("robot", "Load and validate a robot file and print its summary");
  robot->add_option("FILE", robot_path, "robot file (TOML); default: the built-in paper robot");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitInputError;
  }

  try {
    if (run->parsed()) return PrintRobot("");
    if (robot->parsed()) return PrintRobot(robot_path);
  } catch (const dasr::InputError& e) {
    std::fprintf(stderr, "dasr: error: %s\n", e.what());
    return kExitInputError;
  }
  return 0;
}
