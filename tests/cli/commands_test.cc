// The commands that explain themselves (issue 15): dasr list, dasr params, stats and fit --json,
// export to standard output and --wide. The JSON and the wide CSV are read by Python's own json and
// csv modules (tests/cli/commands_check.py), which also compute what they hold independently.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "support/program.h"

namespace {

using dasr::testing::Dasr;
using dasr::testing::ReadAll;
using dasr::testing::Result;
using dasr::testing::RunCommand;
using dasr::testing::TempDir;

const std::string kSource = DASR_SOURCE_DIR;

// The lines of `text` from the one starting with `heading` to the next line that does not start
// with a space (the next section).
std::vector<std::string> Section(const std::string& text, const std::string& heading) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  bool inside = false;
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line[0] != ' ') inside = line.rfind(heading, 0) == 0;
    else if (inside) lines.push_back(line);
  }
  return lines;
}

// The first word of each line (the name a section lists).
std::vector<std::string> Names(const std::vector<std::string>& lines) {
  std::vector<std::string> names;
  for (const std::string& line : lines) {
    std::istringstream in(line);
    std::string name;
    in >> name;
    names.push_back(name);
  }
  return names;
}

// The value of `key = "..."` in a TOML file, read with a regular expression (not dasr's reader).
std::string TomlString(const std::filesystem::path& file, const std::string& key) {
  std::smatch m;
  const std::string text = ReadAll(file);
  return std::regex_search(text, m, std::regex("(^|\n)" + key + " = \"([^\"]*)\"")) ? m[2].str() : "";
}

// The stems of the *.toml files directly in `folder` of the source tree, sorted.
std::vector<std::string> TomlStems(const std::string& folder) {
  std::vector<std::string> stems;
  for (const auto& entry : std::filesystem::directory_iterator(kSource + "/" + folder)) {
    if (entry.path().extension() == ".toml") stems.push_back(entry.path().stem().string());
  }
  std::sort(stems.begin(), stems.end());
  return stems;
}

std::vector<std::string> Sorted(std::vector<std::string> v) {
  std::sort(v.begin(), v.end());
  return v;
}

TEST(Commands, ListNamesEveryShippedCampaignScenarioAndRobotWithItsDescription) {
  const Result r = Dasr("list");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::vector<std::string> campaigns = Section(r.output, "campaigns"), scenarios = Section(r.output, "scenarios"),
                                  robots = Section(r.output, "robots");
  EXPECT_EQ(Sorted(Names(campaigns)), TomlStems("campaigns")) << r.output;
  EXPECT_EQ(Sorted(Names(scenarios)), TomlStems("campaigns/scenarios")) << r.output;
  std::vector<std::string> robot_files;  // TOML robots and URDF robots (not their .dasr.toml sidecars)
  for (const auto& entry : std::filesystem::directory_iterator(kSource + "/campaigns/robots")) {
    const std::string file = entry.path().filename().string();
    if ((file.ends_with(".toml") && !file.ends_with(".dasr.toml")) || file.ends_with(".urdf")) robot_files.push_back(file);
  }
  EXPECT_EQ(Sorted(Names(robots)), Sorted(robot_files)) << r.output;
  for (const auto& [folder, lines] : {std::pair{"campaigns", campaigns}, std::pair{"campaigns/scenarios", scenarios}}) {
    for (const std::string& line : lines) {
      const std::string stem = Names({line})[0];
      const std::string description = TomlString(kSource + "/" + folder + "/" + stem + ".toml", "description");
      ASSERT_FALSE(description.empty()) << stem;
      EXPECT_NE(line.find(description), std::string::npos) << line;
    }
  }
  // The campaign line says how many trials of which scenario: read here from the file itself.
  const std::string trials = std::regex_replace(ReadAll(kSource + "/campaigns/paper_disturbance.toml"),
                                                std::regex("[\\s\\S]*\ntrials = (\\d+)[\\s\\S]*"), "$1");
  EXPECT_NE(r.output.find("  paper_disturbance    " + trials + " trials of S2: "), std::string::npos) << r.output;
  for (const char* file : {"paper.toml", "paper.urdf"}) {  // the same robot, as TOML and as URDF with its sidecar
    EXPECT_NE(r.output.find(fmt::format("  {:<20} 438.0 kg: 6-joint mission arm, 3-joint balance arm, 3 reaction wheels", file)),
              std::string::npos) << r.output;
  }
  // What the headings tell a reader to type works.
  EXPECT_EQ(Dasr("robot builtin:campaigns/robots/paper.toml").exit_code, 0);
}

TEST(Commands, ListNamesEveryPlannerOfTheReadmeAndEachRuns) {
  const Result r = Dasr("list");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::vector<std::string> planners = Names(Section(r.output, "planners"));
  // The README's planner table, independently of the program's list.
  const std::string readme = ReadAll(kSource + "/README.md");
  const std::string table = readme.substr(readme.find("### Planners"), readme.find("## Scenario files") - readme.find("### Planners"));
  std::vector<std::string> documented;
  const std::regex row("\n\\| `([a-z_]+)` \\| ");
  for (auto it = std::sregex_iterator(table.begin(), table.end(), row); it != std::sregex_iterator(); ++it) documented.push_back((*it)[1]);
  EXPECT_EQ(Sorted(planners), Sorted(documented)) << r.output;
  for (const std::string& line : Section(r.output, "planners")) EXPECT_GT(line.size(), 40u) << "no description: " << line;
  for (const std::string& planner : planners) {
    const Result run = Dasr("scenario " + kSource + "/tests/data/half_second_S1.toml --planner " + planner);
    EXPECT_EQ(run.exit_code, 0) << planner << ": " << run.output;
    EXPECT_NE(run.output.find("half_second_S1: " + planner + " "), std::string::npos) << run.output;
  }
}

// The rows of `dasr params` output's nominal section, by parameter: {unit, nominal}.
std::map<std::string, std::pair<std::string, std::string>> Nominal(const std::string& output) {
  std::map<std::string, std::pair<std::string, std::string>> rows;
  const std::size_t from = output.find("\nnominal values in scenario ");
  std::istringstream in(output.substr(from == std::string::npos ? output.size() : from + 1));
  std::string line;
  std::getline(in, line);  // the heading
  std::getline(in, line);  // the column names
  while (std::getline(in, line)) {
    const std::string name = line.substr(0, line.find(' '));
    const std::string unit = line.size() > 47 ? line.substr(47, 7) : "";
    rows[name] = {unit.substr(0, unit.find_last_not_of(' ') + 1), line.size() > 55 ? line.substr(55) : ""};
  }
  return rows;
}

TEST(Commands, ParamsGivesEveryParameterOfTheTableItsUnitAndTheScenariosNominalValue) {
  const Result r = Dasr("params");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const Result alias = Dasr("run --list-parameters");
  EXPECT_EQ(alias.output, r.output) << "dasr run --list-parameters is not dasr params";
  EXPECT_EQ(Dasr("params S1").output, r.output) << "the default is not S1";
  EXPECT_NE(r.output.find("nominal values in scenario S1 (builtin:campaigns/scenarios/S1.toml)"), std::string::npos) << r.output;
  const auto nominal = Nominal(r.output);
  // Values read here from the shipped files with regular expressions, not by dasr's readers.
  const std::string robot = ReadAll(kSource + "/campaigns/robots/paper.toml");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(robot, m, std::regex("\\[base\\]\nmass_kg = ([0-9.]+)")));
  EXPECT_EQ(nominal.at("robot.base.mass_kg"), std::make_pair(std::string("kg"), std::to_string(std::stoi(m[1]))));
  std::ptrdiff_t links = 0;
  for (auto it = robot.find("[[mission_arm.links]]"); it != std::string::npos; it = robot.find("[[mission_arm.links]]", it + 1)) ++links;
  ASSERT_EQ(links, 6);
  for (int i = 0; i < links; ++i) EXPECT_EQ(nominal.count("robot.mission_arm.links[" + std::to_string(i) + "].mass_kg"), 1u) << i;
  EXPECT_EQ(nominal.count("robot.mission_arm.links[6].mass_kg"), 0u);
  EXPECT_EQ(nominal.at("planner.k_e_per_s"), std::make_pair(std::string("1/s"), std::string("[2, 2, 2, 2, 2, 2]")));
  EXPECT_EQ(nominal.at("planner.xi").second, "0.05");
  EXPECT_EQ(nominal.at("path.duration_s"), std::make_pair(std::string("s"), std::string("10")));
  EXPECT_EQ(nominal.at("disturbances[i].start_s").second, "none: the scenario has no disturbances") << r.output;
  EXPECT_EQ(nominal.count("plant_robot.base.mass_kg"), 0u) << "S1 has one robot: plant_robot.* is robot.*";
  // Every pattern of the table has a row: an instance, or "none" with the reason.
  const std::string table = r.output.substr(0, r.output.find("\nnominal values"));
  std::istringstream in(table);
  std::string line;
  std::getline(in, line);
  int patterns = 0;
  while (std::getline(in, line)) {
    const std::string pattern = line.substr(0, line.find(' '));
    if (pattern.rfind("plant_robot.", 0) == 0) continue;
    ++patterns;
    const std::string first = std::regex_replace(pattern, std::regex("\\[i\\]"), "[0]");
    EXPECT_TRUE(nominal.count(first) == 1 || nominal.count(pattern) == 1) << pattern;
    const std::string unit = line.substr(45, 7);
    if (nominal.count(first) == 1) {
      EXPECT_EQ(nominal.at(first).first, unit.substr(0, unit.find_last_not_of(' ') + 1)) << pattern;
    }
  }
  EXPECT_GT(patterns, 30);
  // S2's knock, as its file states it.
  const Result s2 = Dasr("params S2");
  ASSERT_EQ(s2.exit_code, 0) << s2.output;
  const std::string s2_text = ReadAll(kSource + "/campaigns/scenarios/S2.toml");
  ASSERT_TRUE(std::regex_search(s2_text, m, std::regex("\nstart_s = ([0-9.]+)")));
  EXPECT_EQ(Nominal(s2.output).at("disturbances[0].start_s").second, std::to_string(std::stoi(m[1]))) << s2.output;
  EXPECT_EQ(Nominal(s2.output).count("disturbances[1].start_s"), 0u);
  // A scenario with a plant robot of its own lists both robots.
  const std::filesystem::path two_robots = TempDir("params_two_robots.toml");
  std::string text = ReadAll(kSource + "/tests/data/half_second_S1.toml");
  const std::string robot_line = "robot = \"../../campaigns/robots/paper.toml\"";
  const std::string paper = "\"" + kSource + "/campaigns/robots/paper.toml\"";
  text.replace(text.find(robot_line), robot_line.size(), "robot = " + paper + "\nplant_robot = " + paper);
  std::ofstream(two_robots) << text;
  const Result mismatch = Dasr("params " + two_robots.string());
  ASSERT_EQ(mismatch.exit_code, 0) << mismatch.output;
  EXPECT_EQ(Nominal(mismatch.output).at("plant_robot.base.mass_kg"), nominal.at("robot.base.mass_kg")) << mismatch.output;
  EXPECT_EQ(Nominal(mismatch.output).count("plant_robot.wheels[2].spin_inertia_kgm2"), 1u) << mismatch.output;
  EXPECT_EQ(Dasr("params /nonexistent.toml").exit_code, 2);
}

// The campaign of the stats, fit and export tests: the small campaign over a path that comes to rest
// after 0.1 s (so that the end-effector channels have decay windows and line fits), in a folder of
// the test's own (ctest runs each test as a process of its own, perhaps beside the others).
class CommandsOnACampaign : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = TempDir(std::string("commands_") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
    std::ofstream(dir_ / "settle.toml") << dasr::testing::TestCampaignText("small", "settle_S1.toml");
    const Result run = Dasr("run " + (dir_ / "settle.toml").string() + " --no-report --out " + out().string());
    ASSERT_EQ(run.exit_code, 0) << run.output;
    ASSERT_EQ(Dasr("export " + out().string()).exit_code, 0);  // out/trials.csv, the narrow table
  }
  std::filesystem::path out() const { return dir_ / "out"; }
  // `dasr ARGS > FILE`: its standard output alone, in FILE; the Result holds its standard error.
  Result ToFile(const std::string& args, const std::string& file) const {
    return RunCommand("{ " + std::string(DASR_BINARY) + " " + args + " > " + (dir_ / file).string() + "; }");
  }
  static Result Check(const std::string& args) { return RunCommand("python3 " + kSource + "/tests/cli/commands_check.py " + args); }
  std::string In(const std::string& file) const { return (dir_ / file).string(); }
  std::filesystem::path dir_;
};

TEST_F(CommandsOnACampaign, StatsJsonHoldsWhatTheTextPrintsAndWhatTheRowsSay) {
  for (const char* confidence : {"0.9", "0.99"}) {
    const std::string c = std::string(" --confidence ") + confidence;
    ASSERT_EQ(ToFile("stats " + out().string() + c + " --json", "stats.json").exit_code, 0);
    ASSERT_EQ(ToFile("stats " + out().string() + c, "stats.txt").exit_code, 0);
    const Result check = Check("stats " + In("stats.json") + " " + In("stats.txt") + " " + (out() / "trials.csv").string());
    EXPECT_EQ(check.exit_code, 0) << check.output;
    EXPECT_NE(check.output.find("ok: stats: "), std::string::npos) << check.output;
  }
  // A number a text cannot carry exactly: round-trip digits, and JSON's null for what has no value.
  const std::string json = ReadAll(In("stats.json"));
  EXPECT_EQ(json.find("NaN"), std::string::npos);
  EXPECT_EQ(json.find("Infinity"), std::string::npos);
  EXPECT_TRUE(std::regex_search(json, std::regex("\"estimate\": -?[0-9]\\.[0-9]{12,}"))) << json.substr(0, 2000);
}

TEST_F(CommandsOnACampaign, FitJsonHoldsWhatTheTextPrintsAndTheLineFitsAgain) {
  ASSERT_EQ(ToFile("fit " + out().string() + " --json", "fit.json").exit_code, 0);
  ASSERT_EQ(ToFile("fit " + out().string(), "fit.txt").exit_code, 0);
  const Result check = Check("fit " + In("fit.json") + " " + In("fit.txt") + " " + (out() / "trials.csv").string() + " " +
                             (out() / "campaign.sqlite").string());
  EXPECT_EQ(check.exit_code, 0) << check.output;
  EXPECT_NE(check.output.find("ok: fit: 4 channels, 2 line fits"), std::string::npos) << check.output;
}

TEST_F(CommandsOnACampaign, ExportToStandardOutputWritesTheCsvAndNothingElse) {
  const Result r = ToFile("export " + out().string() + " --output -", "stdout.csv");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output, "") << "export --output - printed on standard error";
  EXPECT_EQ(ReadAll(In("stdout.csv")), ReadAll(out() / "trials.csv"));
  EXPECT_FALSE(std::filesystem::exists("-")) << "export --output - wrote a file called -";
  // The wide table too.
  ASSERT_EQ(ToFile("export " + out().string() + " --wide --output -", "wide_stdout.csv").exit_code, 0);
  ASSERT_EQ(Dasr("export " + out().string() + " --wide --output " + In("wide.csv")).exit_code, 0);
  EXPECT_EQ(ReadAll(In("wide_stdout.csv")), ReadAll(In("wide.csv")));
}

TEST_F(CommandsOnACampaign, WideExportSpreadsEveryInputIntoColumnsWithUnitsAndTheNarrowValues) {
  ASSERT_EQ(Dasr("export " + out().string() + " --wide --output " + In("wide.csv")).exit_code, 0);
  const Result check = Check("wide " + In("wide.csv") + " " + (out() / "trials.csv").string());
  EXPECT_EQ(check.exit_code, 0) << check.output;
  // small.toml's inputs: 1 + 9 + 9 + 1 + 6 + 6 + 3 + 1 components.
  EXPECT_NE(check.output.find("ok: wide: "), std::string::npos) << check.output;
  EXPECT_NE(check.output.find("(36 input components), 40 rows"), std::string::npos) << check.output;
  const std::string header = ReadAll(In("wide.csv")).substr(0, ReadAll(In("wide.csv")).find('\n'));
  for (const char* column : {"trial,outcome,detail,robot.base.mass_kg [kg],robot.base.inertia_kgm2[0] [kg m^2]",
                             ",robot.base.inertia_kgm2[8] [kg m^2],", ",planner.k_e_per_s[5] [1/s],",
                             ",path.goal.mission_arm_joints_rad[0] [rad],", ",plant_robot.mission_arm.links[1].a_m[2] [m],",
                             ",final_position_error_m [m],", ",\"momentum_residual [N s, N m s]\",", ",min_sigma_Jm [1],", ",base_hold_end,"}) {
    EXPECT_NE(header.find(column), std::string::npos) << column << "\n" << header;
  }
}

TEST(Commands, WideExportRefusesInputsWhoseColumnsWouldShareAName) {
  // A dispersed vector and one of its entries would both make path.goal.mission_arm_joints_rad[0] [rad].
  const std::filesystem::path dir = TempDir("commands_wide_collision");
  std::filesystem::create_directories(dir);
  std::string text = dasr::testing::TestCampaignText("small", "half_second_S1.toml");
  text.replace(text.find("trials = 40"), 11, "trials = 2");
  text.replace(text.find("[retention]"), 11, "[[dispersions]]\nparameter = \"path.goal.mission_arm_joints_rad\"\n"
               "distribution = \"normal\"\nmode = \"offset\"\nsigma = 0.1\nunit = \"deg\"\n\n[retention]");
  std::ofstream(dir / "collision.toml") << text;
  ASSERT_EQ(Dasr("run " + (dir / "collision.toml").string() + " --no-report --out " + (dir / "out").string()).exit_code, 0);
  const Result wide = Dasr("export " + (dir / "out").string() + " --wide --output -");
  EXPECT_EQ(wide.exit_code, 2) << wide.output;
  EXPECT_NE(wide.output.find("columns of one name, path.goal.mission_arm_joints_rad[0] [rad] ("), std::string::npos) << wide.output;
  EXPECT_EQ(Dasr("export " + (dir / "out").string() + " --output -").exit_code, 0) << "the narrow export holds them";
}

}  // namespace
