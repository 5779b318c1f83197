#include "cli/list_command.h"

#include <filesystem>
#include <fmt/format.h>

#include "campaign/campaign.h"
#include "common/builtin_files.h"
#include "common/toml_reader.h"
#include "robot/robot_file.h"
#include "scenario/scenario_file.h"

namespace dasr {
namespace {

constexpr const char* kLine = "  {:<20} {}\n";

// The shipped files directly in `folder` ("campaigns", "campaigns/scenarios") ending in `extension`,
// in build order; a URDF robot's sidecar (NAME.dasr.toml) is not a file of its own.
std::vector<embedded::EmbeddedFile> ShippedIn(const std::string& folder, const char* extension = ".toml") {
  std::vector<embedded::EmbeddedFile> files;
  for (const embedded::EmbeddedFile& file : embedded::Files()) {
    const std::filesystem::path path(file.path);
    if (path.parent_path() == folder && path.extension() == extension && !file.path.ends_with(".dasr.toml")) files.push_back(file);
  }
  return files;
}

std::string Stem(const embedded::EmbeddedFile& file) { return std::filesystem::path(file.path).stem().string(); }
std::string SourceOf(const embedded::EmbeddedFile& file) { return std::string(kBuiltinPrefix) + std::string(file.path); }

}  // namespace

std::string FormatShippedList() {
  std::string out = "campaigns (dasr run NAME; dasr run NAME --dry-run shows its inputs; with no NAME: default)\n";
  for (const embedded::EmbeddedFile& file : ShippedIn("campaigns")) {
    const Campaign c = LoadCampaign(SourceOf(file));
    const std::string trials = c.estimator.Rare() ? fmt::format("at most {} trials", c.trials) : fmt::format("{} trials", c.trials);
    out += fmt::format(kLine, Stem(file), fmt::format("{} of {}: {}", trials, c.base.name, c.description));
  }
  out += "scenarios (dasr scenario NAME; dasr params NAME lists its nominal values)\n";
  for (const embedded::EmbeddedFile& file : ShippedIn("campaigns/scenarios")) {
    const Scenario s = LoadScenario(SourceOf(file));
    TomlReader toml = TomlReader::Parse(file.text, SourceOf(file));
    const std::string description = toml.Has("description") ? toml.String("description") : "";
    out += fmt::format(kLine, Stem(file), fmt::format("{} ({:g} s, control period {:g} s, planner {})", description, s.horizon,
                                                      s.control_period, s.planner.name));
  }
  out += "robots (dasr robot builtin:campaigns/robots/FILE; paper.toml is the default of dasr robot and of the scenarios)\n";
  std::vector<embedded::EmbeddedFile> robots = ShippedIn("campaigns/robots");
  for (const embedded::EmbeddedFile& file : ShippedIn("campaigns/robots", ".urdf")) robots.push_back(file);
  for (const embedded::EmbeddedFile& file : robots) {
    const Robot r = LoadRobotFile(SourceOf(file));
    out += fmt::format(kLine, std::filesystem::path(file.path).filename().string(), fmt::format("{:.1f} kg: {}-joint mission arm, {}-joint balance arm, {} reaction wheels",
                                                      r.total_mass(), r.num_joints(ArmId::kMission), r.num_joints(ArmId::kBalance),
                                                      r.num_wheels()));
  }
  out += "planners (dasr scenario NAME --planner P; [planner] name = \"P\" in a scenario file)\n";
  for (const std::string& name : PlannerOptions::Names()) out += fmt::format(kLine, name, PlannerOptions::Describe(name));
  return out;
}

}  // namespace dasr
