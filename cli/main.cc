// dasr — the command line. Each subcommand is a thin layer over the engine; input errors
// (InputError, bad command-line arguments) print one message and exit with code 2.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <string>

#include "cli/scenario_json.h"
#include "common/input_error.h"
#include "reports/paper_report.h"
#include "reports/series_csv.h"
#include "scenario/run_scenario.h"
#include "scenario/scenario_file.h"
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

int RunOneScenario(const std::string& path_or_name, const std::string& planner, bool json,
                   const std::string& series_path) {
  dasr::Scenario scenario = dasr::LoadScenario(path_or_name);
  if (!planner.empty()) scenario.planner = dasr::PlannerOptions::ForName(planner, scenario.planner);
  dasr::RunOptions options;
  options.record_series = !series_path.empty();
  const dasr::ScenarioResult result = dasr::RunScenario(scenario, options);
  if (!series_path.empty()) dasr::WriteSeriesCsv(series_path, result.series);
  if (json) {
    std::printf("%s\n", dasr::ScenarioResultJson(scenario.name, result).c_str());
  } else {
    std::printf("%s: %s\n", scenario.name.c_str(), result.Brief().c_str());
  }
  return 0;
}

int WritePaper(const std::string& outdir) {
  const dasr::PaperReport report = dasr::WritePaperReport(outdir);
  std::printf("%s\n", report.table_markdown.c_str());
  for (const std::string& file : report.files) std::printf("wrote %s\n", file.c_str());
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

  std::string scenario_arg, planner_name, series_path;
  bool json = false;
  CLI::App* scenario = app.add_subcommand("scenario", "Run one scenario and print its metrics");
  scenario->add_option("SCENARIO", scenario_arg, "scenario file (TOML) or shipped name (S1, S2)")->required();
  scenario->add_flag("--json", json, "print one JSON object");
  scenario->add_option("--planner", planner_name, "override the scenario's planner")
      ->check(CLI::IsMember(dasr::PlannerOptions::Names()));
  scenario->add_option("--series", series_path, "also write the time series (one row per control period) as CSV");

  std::string paper_dir;
  CLI::App* paper = app.add_subcommand("paper", "Run S1 and S2 with both planners; write CSVs, SVG figures and comparison.md");
  paper->add_option("OUTDIR", paper_dir, "output folder (created if missing)")->required();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitInputError;
  }

  try {
    if (run->parsed()) return PrintRobot("");
    if (robot->parsed()) return PrintRobot(robot_path);
    if (scenario->parsed()) return RunOneScenario(scenario_arg, planner_name, json, series_path);
    if (paper->parsed()) return WritePaper(paper_dir);
  } catch (const dasr::InputError& e) {
    std::fprintf(stderr, "dasr: error: %s\n", e.what());
    return kExitInputError;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dasr: failed: %s\n", e.what());
    return 1;
  }
  return 0;
}
