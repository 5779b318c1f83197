// The planner registry (planner/controller.h): the shipped planners, registered on first use, and
// the plug-ins a program registers before dasr::Main.
#include <cmath>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <map>
#include <mutex>
#include <stdexcept>

#include "common/input_error.h"
#include "planner/controller.h"
#include "planner/planner.h"

namespace dasr {
namespace {

bool IsName(const std::string& name, const char* also) {
  if (name.empty() || name.size() > 64) return false;
  for (const char c : name) {
    const bool plain = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
    if (!plain && std::string_view(also).find(c) == std::string_view::npos) return false;
  }
  return true;
}

struct Registry {
  std::mutex mutex;
  std::vector<std::string> names;                    // in registration order
  std::map<std::string, PlannerDefinition> planners;  // node-based: references stay valid

  Registry() {
    for (auto& [name, definition] : ShippedPlanners()) Add(name, std::move(definition));
  }
  void Add(const std::string& name, PlannerDefinition definition) {
    if (!IsName(name, "-")) throw std::invalid_argument("RegisterPlanner: '" + name + "' is not a name (letters, digits, '_', '-')");
    if (!definition.make) throw std::invalid_argument("RegisterPlanner(\"" + name + "\"): no factory (PlannerDefinition::make)");
    for (std::size_t i = 0; i < definition.options.size(); ++i) {
      const PlannerOptionSpec& o = definition.options[i];
      const std::string at = "RegisterPlanner(\"" + name + "\"): option '" + o.name + "'";
      if (!IsName(o.name, "")) throw std::invalid_argument(at + " is not a name (letters, digits, '_')");
      for (std::size_t j = 0; j < i; ++j) {
        if (definition.options[j].name == o.name) throw std::invalid_argument(at + " is declared twice");
      }
      if (std::isnan(o.min) || std::isnan(o.max) || !(o.min <= o.default_value && o.default_value <= o.max) ||
          !std::isfinite(o.default_value)) {
        throw std::invalid_argument(at + fmt::format(": default {} is not finite or not in [{}, {}]", o.default_value, o.min, o.max));
      }
    }
    if (!planners.emplace(name, std::move(definition)).second) {
      throw std::invalid_argument("RegisterPlanner: a planner '" + name + "' is already registered");
    }
    names.push_back(name);
  }
};

Registry& TheRegistry() {
  static Registry registry;
  return registry;
}

}  // namespace

void RegisterPlanner(const std::string& name, PlannerDefinition definition) {
  Registry& r = TheRegistry();
  const std::lock_guard<std::mutex> lock(r.mutex);
  r.Add(name, std::move(definition));
}

const PlannerDefinition& FindPlanner(const std::string& name) {
  Registry& r = TheRegistry();
  const std::lock_guard<std::mutex> lock(r.mutex);
  const auto found = r.planners.find(name);
  if (found == r.planners.end()) {
    throw InputError(fmt::format("unknown planner '{}' (known: {})", name, fmt::join(r.names, ", ")));
  }
  return found->second;
}

std::vector<std::string> PlannerOptions::Names() {
  Registry& r = TheRegistry();
  const std::lock_guard<std::mutex> lock(r.mutex);
  return r.names;
}

std::string PlannerOptions::Describe(const std::string& name) { return FindPlanner(name).description; }

PlannerOptions PlannerOptions::ForName(const std::string& name, const PlannerOptions& base) {
  const PlannerDefinition& definition = FindPlanner(name);
  PlannerOptions out = base;
  out.name = name;
  out.options.clear();
  for (const PlannerOptionSpec& o : definition.options) out.options.emplace_back(o.name, o.default_value);
  return out;
}

double PlannerOptions::Option(std::string_view key) const {
  for (const auto& [name, value] : options) {
    if (name == key) return value;
  }
  throw std::out_of_range(fmt::format("planner '{}' has no option '{}'", name, key));
}

std::unique_ptr<Controller> MakeController(const Robot& robot, const PlannerOptions& options) {
  std::unique_ptr<Controller> controller = FindPlanner(options.name).make(robot, options);
  if (controller == nullptr) throw std::runtime_error("planner '" + options.name + "': its factory made no controller");
  return controller;
}

}  // namespace dasr
