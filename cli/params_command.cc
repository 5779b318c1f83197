#include "cli/params_command.h"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <optional>
#include <vector>

#include "campaign/parameters.h"

namespace dasr {
namespace {

// `pattern` with its "[i]" made "[index]".
std::string Instance(const std::string& pattern, std::int64_t index) {
  std::string name = pattern;
  const std::size_t at = name.find("[i]");
  return at == std::string::npos ? name : name.replace(at, 3, fmt::format("[{}]", index));
}

// Shortest text that reads back to the same doubles: "400", "[0.1, 0, 2.5]".
std::string Shown(const Eigen::VectorXd& v) {
  if (v.size() == 1) return fmt::format("{}", v[0]);
  return fmt::format("[{}]", fmt::join(std::vector<double>(v.data(), v.data() + v.size()), ", "));
}

}  // namespace

std::string FormatParameters(const Scenario& scenario) {
  const bool one_robot = scenario.robot == scenario.plant_robot;
  std::string out = FormatParameterTable();
  out += fmt::format("\nnominal values in scenario {} ({}), SI units{}\n", scenario.name, scenario.source,
                     one_robot ? "; plant_robot.* as robot.* (the scenario has one robot)" : "");
  out += fmt::format("{:<46} {:<7} {}\n", "parameter", "unit", "nominal");
  TrialEdit edit(scenario);
  for (const ParameterSpec& spec : ParameterTable()) {
    if (one_robot && spec.model == ParameterModel::kPlantRobot) continue;
    if (spec.pattern == kPlannerOptionPattern) {  // one row per option the scenario's planner declares
      const PlannerDefinition& planner = FindPlanner(scenario.planner.name);
      if (planner.options.empty()) out += fmt::format("{:<46} {:<7} none: planner '{}' has no options\n", spec.pattern, "", scenario.planner.name);
      for (std::size_t i = 0; i < planner.options.size(); ++i) {
        out += fmt::format("{:<46} {:<7} {}\n", kPlannerOptionPrefix + planner.options[i].name, planner.options[i].unit,
                           scenario.planner.options[i].second);
      }
      continue;
    }
    const bool indexed = spec.pattern.find("[i]") != std::string::npos;
    for (std::int64_t i = 0;; ++i) {
      std::string why;
      const std::optional<BoundParameter> bound = BindParameter(scenario, Instance(spec.pattern, i), &why);
      if (!bound) {
        if (i == 0) out += fmt::format("{:<46} {:<7} none: {}\n", spec.pattern, SiUnit(spec.dimension), why);
        break;
      }
      out += fmt::format("{:<46} {:<7} {}\n", bound->name, SiUnit(spec.dimension), Shown(edit.Read(*bound)));
      if (!indexed) break;
    }
  }
  return out;
}

}  // namespace dasr
