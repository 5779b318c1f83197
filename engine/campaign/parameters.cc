#include "campaign/parameters.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <stdexcept>

#include "math/inertia.h"

namespace dasr {
namespace {

using Found = std::optional<ParameterTarget>;

// Entry i of `list`, or nullptr with *error naming the range: "the arm has links 0 to 5".
template <typename T>
T* Entry(std::vector<T>& list, std::int64_t i, const char* owner, const char* what, std::string* error) {
  if (i >= 0 && i < static_cast<std::int64_t>(list.size())) return &list[static_cast<std::size_t>(i)];
  *error = list.empty() ? fmt::format("{} has no {}", owner, what) : fmt::format("{} has {} 0 to {}", owner, what, list.size() - 1);
  return nullptr;
}

// One robot leaf ("base.mass_kg"), for both the "robot." and the "plant_robot." table entries.
struct RobotLeaf {
  std::string path;
  const char* dimension;
  const char* meaning;
  int size;
  std::function<Found(RobotParams&, std::int64_t, std::string*)> at;
};

// A field of link i of an arm.
template <typename Field>
std::function<Found(RobotParams&, std::int64_t, std::string*)> LinkField(ArmParams RobotParams::*arm, Field field) {
  return [arm, field](RobotParams& p, std::int64_t i, std::string* error) -> Found {
    LinkParams* link = Entry((p.*arm).links, i, "the arm", "links", error);
    if (link == nullptr) return std::nullopt;
    return ParameterTarget(&(link->*field));
  };
}

std::vector<RobotLeaf> RobotLeaves() {
  std::vector<RobotLeaf> leaves = {
      {"base.mass_kg", "mass", "base mass", 1, [](RobotParams& p, std::int64_t, std::string*) -> Found { return &p.base_mass; }},
      {"base.inertia_kgm2", "inertia", "base inertia about C0, in B", 9,
       [](RobotParams& p, std::int64_t, std::string*) -> Found { return &p.base_inertia; }},
  };
  for (const auto& [name, arm] : {std::pair{"mission_arm", &RobotParams::mission_arm},
                                  std::pair{"balance_arm", &RobotParams::balance_arm}}) {
    const std::string a = name;
    leaves.push_back({a + ".b0_m", "length", "C0 to joint 1, in the mount frame", 3,
                      // An init-capture: clang 14 (the fuzz build) cannot capture a structured binding.
                      [member = arm](RobotParams& p, std::int64_t, std::string*) -> Found { return &(p.*member).b0; }});
    leaves.push_back({a + ".links[i].mass_kg", "mass", "link mass", 1, LinkField(arm, &LinkParams::mass)});
    leaves.push_back({a + ".links[i].inertia_kgm2", "inertia", "link inertia about its centre of mass, in its frame", 9,
                      LinkField(arm, &LinkParams::inertia)});
    leaves.push_back({a + ".links[i].a_m", "length", "joint i to the link's centre of mass", 3, LinkField(arm, &LinkParams::a)});
    leaves.push_back({a + ".links[i].b_m", "length", "the link's centre of mass to joint i+1", 3, LinkField(arm, &LinkParams::b)});
  }
  leaves.push_back({"wheels[i].spin_inertia_kgm2", "inertia", "a reaction wheel's spin inertia", 1,
                    [](RobotParams& p, std::int64_t i, std::string* error) -> Found {
                      WheelParams* w = Entry(p.wheels, i, "the robot", "wheels", error);
                      if (w == nullptr) return std::nullopt;
                      return &w->spin_inertia;
                    }});
  return leaves;
}

using ScenarioAt = std::function<Found(Scenario&, std::int64_t, std::string*)>;

// A scalar or vector field reached without an index.
template <typename Get>
ScenarioAt Plain(Get get) {
  return [get](Scenario& s, std::int64_t, std::string*) -> Found { return ParameterTarget(get(s)); };
}

// A servo field, which exists only on the dynamic plant (a kinematic plant would ignore it).
template <typename Get>
ScenarioAt ServoField(Get get) {
  return [get](Scenario& s, std::int64_t, std::string* error) -> Found {
    if (s.plant.model != PlantModel::kDynamic) {
      return *error = "acts on the dynamic plant only: set [plant] model = \"dynamic\" (in the scenario or the campaign)", std::nullopt;
    }
    return ParameterTarget(get(s));
  };
}

// A field of disturbance i.
template <typename Field>
ScenarioAt PulseField(Field field) {
  return [field](Scenario& s, std::int64_t i, std::string* error) -> Found {
    Disturbance* d = Entry(s.plant.disturbances, i, "the scenario", "disturbances", error);
    if (d == nullptr) return std::nullopt;
    return ParameterTarget(&(d->*field));
  };
}

// Entry i of a joint vector.
ScenarioAt JointEntry(Eigen::VectorXd* (*vector)(Scenario&), const char* owner) {
  return [vector, owner](Scenario& s, std::int64_t i, std::string* error) -> Found {
    Eigen::VectorXd* q = vector(s);
    if (q == nullptr) return *error = "the path's goal is a pose, not joint angles", std::nullopt;
    if (i < 0 || i >= q->size()) return *error = fmt::format("{} has joints 0 to {}", owner, q->size() - 1), std::nullopt;
    return &(*q)[i];
  };
}

// The goal's joint angles, or nullptr when the goal is a pose.
Eigen::VectorXd* GoalJoints(Scenario& s) { return s.goal.from_joints ? &s.goal.mission_arm_joints : nullptr; }

// A path-generator field, which exists only with a joint-angle goal.
ScenarioAt GeneratorField(double PathGoal::*field) {
  return [field](Scenario& s, std::int64_t, std::string* error) -> Found {
    if (!s.goal.from_joints) return *error = "the path's goal is a pose, not joint angles", std::nullopt;
    return &(s.goal.*field);
  };
}

std::vector<ParameterSpec> BuildTable() {
  std::vector<ParameterSpec> table;
  for (const auto& [prefix, model] : {std::pair{"robot.", ParameterModel::kRobot}, std::pair{"plant_robot.", ParameterModel::kPlantRobot}}) {
    for (const RobotLeaf& leaf : RobotLeaves()) table.push_back({prefix + leaf.path, leaf.dimension, leaf.meaning, leaf.size, model, leaf.at, {}});
  }
  auto add = [&table](const char* pattern, const char* dimension, int size, ParameterModel model, const char* meaning, ScenarioAt at) {
    table.push_back({pattern, dimension, meaning, size, model, {}, std::move(at)});
  };
  using M = ParameterModel;
  add("planner.k_e_per_s", "rate", 6, M::kPlanner, "end-effector gains, per axis [x y z, attitude x y z]", Plain([](Scenario& s) { return &s.planner.k_e; }));
  add("planner.k_0_per_s", "rate", 6, M::kPlanner, "base gains, per axis", Plain([](Scenario& s) { return &s.planner.k_0; }));
  add("planner.xi", "1", 1, M::kPlanner, "singular threshold", Plain([](Scenario& s) { return &s.planner.xi; }));
  add("planner.lambda_m", "1", 1, M::kPlanner, "largest damping", Plain([](Scenario& s) { return &s.planner.lambda_m; }));
  add(kPlannerOptionPattern, "1", 1, M::kPlanner, "one of the scenario's planner's own options ([planner.options]; dasr params lists them)",
      [](Scenario& s, std::int64_t i, std::string* error) -> Found {
        if (i < 0 || i >= static_cast<std::int64_t>(s.planner.options.size())) return *error = "no such planner option", std::nullopt;
        return &s.planner.options[static_cast<std::size_t>(i)].second;
      });
  add("plant.joint_rate_limit_rad_s", "angular_rate", 1, M::kPlant, "joint rate bound (0: none)",
      Plain([](Scenario& s) { return &s.plant.joint_rate_limit; }));
  add("plant.wheel_speed_limit_rad_s", "angular_rate", 1, M::kPlant, "wheel speed bound (0: none)",
      Plain([](Scenario& s) { return &s.plant.wheel_speed_limit; }));
  add("plant.actuator_time_constant_s", "time", 1, M::kPlant, "first-order lag of every rate (0: none)",
      Plain([](Scenario& s) { return &s.plant.actuator_time_constant; }));
  add("plant.servo_gain", "servo_gain", 1, M::kPlant, "joint velocity servo kv (dynamic plant)",
      ServoField([](Scenario& s) { return &s.plant.servo.gain; }));
  add("plant.wheel_servo_gain", "servo_gain", 1, M::kPlant, "wheel velocity servo kv (dynamic plant)",
      ServoField([](Scenario& s) { return &s.plant.servo.wheel_gain; }));
  add("plant.joint_torque_limit_Nm", "torque", 1, M::kPlant, "joint motor torque bound (dynamic plant; 0: none)",
      ServoField([](Scenario& s) { return &s.plant.servo.joint_torque_limit; }));
  add("plant.wheel_torque_limit_Nm", "torque", 1, M::kPlant, "wheel motor torque bound (dynamic plant; 0: none)",
      ServoField([](Scenario& s) { return &s.plant.servo.wheel_torque_limit; }));
  add("plant.rotor_inertia_kgm2", "inertia", 1, M::kPlant, "joint motor rotor inertia, before the gear (dynamic plant)",
      ServoField([](Scenario& s) { return &s.plant.servo.rotor_inertia; }));
  add("plant.base_position_noise_m", "length", 1, M::kPlant, "std. dev. of the measured base position",
      Plain([](Scenario& s) { return &s.plant.base_position_noise; }));
  add("plant.base_attitude_noise_rad", "angle", 1, M::kPlant, "std. dev. per axis of the measured base attitude",
      Plain([](Scenario& s) { return &s.plant.base_attitude_noise; }));
  add("plant.ee_position_noise_m", "length", 1, M::kPlant, "std. dev. of the measured end-effector position",
      Plain([](Scenario& s) { return &s.plant.ee_position_noise; }));
  add("plant.ee_attitude_noise_rad", "angle", 1, M::kPlant, "std. dev. per axis of the measured end-effector attitude",
      Plain([](Scenario& s) { return &s.plant.ee_attitude_noise; }));
  add("disturbances[i].start_s", "time", 1, M::kDisturbance, "pulse start", PulseField(&Disturbance::start));
  add("disturbances[i].duration_s", "time", 1, M::kDisturbance, "pulse duration", PulseField(&Disturbance::duration));
  add("disturbances[i].linear_impulse_Ns", "momentum", 3, M::kDisturbance, "linear impulse, in N",
      PulseField(&Disturbance::linear_impulse));
  add("disturbances[i].angular_impulse_Nms", "angular_momentum", 3, M::kDisturbance,
      "angular impulse about the base centre of mass, in N", PulseField(&Disturbance::angular_impulse));
  add("path.duration_s", "time", 1, M::kPath, "path duration T", Plain([](Scenario& s) { return &s.path_duration; }));
  add("path.goal.mission_arm_joints_rad", "angle", 0, M::kPath, "goal joint angles (all)",
      [](Scenario& s, std::int64_t, std::string* error) -> Found {
        if (!s.goal.from_joints) return *error = "the path's goal is a pose, not joint angles", std::nullopt;
        return &s.goal.mission_arm_joints;
      });
  add("path.goal.mission_arm_joints_rad[i]", "angle", 1, M::kPath, "one goal joint angle", JointEntry(GoalJoints, "the goal"));
  add("path.goal.turn_angle_rad", "angle", 1, M::kPath, "turn about the end-effector axis after the goal joints",
      Plain([](Scenario& s) { return &s.goal.turn_angle; }));
  add("path.goal.crossing_family", "1", 1, M::kPath, "path generator: 1 wrist, 2 elbow, 3 shoulder",
      GeneratorField(&PathGoal::crossing_family));
  add("path.goal.crossing_offset_rad", "angle", 1, M::kPath, "path generator: the key joint's offset from the singular set",
      GeneratorField(&PathGoal::crossing_offset));
  add("initial_state.base_position_m", "length", 3, M::kInitialState, "initial p_NC0",
      Plain([](Scenario& s) { return &s.initial.p_NC0; }));
  add("initial_state.mission_arm_joints_rad[i]", "angle", 1, M::kInitialState, "one initial mission-arm joint angle",
      JointEntry([](Scenario& s) { return &s.initial.theta_a; }, "the mission arm"));
  add("initial_state.balance_arm_joints_rad[i]", "angle", 1, M::kInitialState, "one initial balance-arm joint angle",
      JointEntry([](Scenario& s) { return &s.initial.theta_b; }, "the balance arm"));
  return table;
}

// Splits "robot.mission_arm.links[12].mass_kg" into the pattern "robot.mission_arm.links[i].mass_kg"
// and the index 12. False for a malformed name (more than one index, an index of over 9 digits).
bool Normalise(const std::string& name, std::string* pattern, std::int64_t* index, std::string* error) {
  pattern->clear();
  *index = -1;
  for (std::size_t i = 0; i < name.size(); ++i) {
    if (name[i] != '[') {
      pattern->push_back(name[i]);
      continue;
    }
    const std::size_t close = name.find(']', i);
    const std::string digits = close == std::string::npos ? "" : name.substr(i + 1, close - i - 1);
    if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos) {
      return *error = "an index is written [0], [1], ...", false;
    }
    if (digits.size() > 9) return *error = "index " + digits + " is out of range", false;
    if (*index >= 0) return *error = "only one index is allowed", false;
    *index = std::stoll(digits);
    *pattern += "[i]";
    i = close;
  }
  return true;
}

bool ValidRobot(const RobotParams& p, const char* which, std::string* why) {
  auto inertia_ok = [](const Eigen::Matrix3d& I) { return I.allFinite() && CheckInertia(I) == InertiaProblem::kNone; };
  if (!(p.base_mass > 0) || !std::isfinite(p.base_mass) || !inertia_ok(p.base_inertia)) {
    *why = std::string(which) + ": base mass or inertia not physical";
    return false;
  }
  for (const ArmParams* arm : {&p.mission_arm, &p.balance_arm}) {
    if (!arm->b0.allFinite()) return *why = std::string(which) + ": an arm's b0 is not finite", false;
    for (const LinkParams& l : arm->links) {
      if (!(l.mass > 0) || !std::isfinite(l.mass) || !inertia_ok(l.inertia) || !l.a.allFinite() || !l.b.allFinite()) {
        *why = std::string(which) + ": a link's mass, inertia or vectors not physical";
        return false;
      }
    }
  }
  for (const WheelParams& w : p.wheels) {
    if (!(w.spin_inertia > 0) || !std::isfinite(w.spin_inertia)) return *why = std::string(which) + ": a wheel's spin inertia <= 0", false;
  }
  return true;
}

// The target of (spec, index) in `edit`: the planner's robot, the plant's, or the scenario.
Found Resolve(const ParameterSpec& spec, std::int64_t index, TrialEdit* edit, std::string* error) {
  switch (spec.model) {
    case ParameterModel::kRobot: return spec.in_robot(edit->robot, index, error);
    case ParameterModel::kPlantRobot: return spec.in_robot(edit->plant_robot, index, error);
    default: return spec.in_scenario(edit->scenario, index, error);
  }
}

}  // namespace

const char* ToString(ParameterModel model) {
  switch (model) {
    case ParameterModel::kRobot: return "robot (planner, and plant if shared)";
    case ParameterModel::kPlantRobot: return "plant's robot";
    case ParameterModel::kPlanner: return "planner options";
    case ParameterModel::kPlant: return "plant options";
    case ParameterModel::kDisturbance: return "disturbance";
    case ParameterModel::kPath: return "path";
    case ParameterModel::kInitialState: return "initial state";
  }
  return "?";
}

const char* SiUnit(const std::string& dimension) {
  if (dimension == "mass") return "kg";
  if (dimension == "inertia") return "kg m^2";
  if (dimension == "length") return "m";
  if (dimension == "angle") return "rad";
  if (dimension == "time") return "s";
  if (dimension == "rate") return "1/s";
  if (dimension == "angular_rate") return "rad/s";
  if (dimension == "momentum") return "N s";
  if (dimension == "angular_momentum") return "N m s";
  if (dimension == "servo_gain") return "N m s/rad";
  if (dimension == "torque") return "N m";
  return "";
}

const std::vector<ParameterSpec>& ParameterTable() {
  static const std::vector<ParameterSpec> table = BuildTable();
  return table;
}

namespace {

const ParameterSpec* SpecOfPattern(const std::string& pattern) {
  for (const ParameterSpec& spec : ParameterTable()) {
    if (spec.pattern == pattern) return &spec;
  }
  return nullptr;
}

}  // namespace

const ParameterSpec* FindParameterSpec(const std::string& name) {
  if (name.starts_with(kPlannerOptionPrefix)) return SpecOfPattern(kPlannerOptionPattern);
  std::string pattern, error;
  std::int64_t index = -1;
  return Normalise(name, &pattern, &index, &error) ? SpecOfPattern(pattern) : nullptr;
}

std::string FormatParameterTable() {
  std::string out = fmt::format("{:<44} {:<7} {:<5} {:<37} {}\n", "parameter", "unit", "size", "changes", "meaning");
  for (const ParameterSpec& p : ParameterTable()) {
    out += fmt::format("{:<44} {:<7} {:<5} {:<37} {}\n", p.pattern, SiUnit(p.dimension), p.size == 0 ? "n" : std::to_string(p.size),
                       ToString(p.model), p.meaning);
  }
  return out;
}

ParameterTarget BoundParameter::Locate(TrialEdit* edit) const {
  std::string error;
  const Found found = Resolve(*spec, index, edit, &error);
  if (!found) throw std::logic_error("parameter " + name + " was bound but is not there: " + error);
  return *found;
}

std::optional<BoundParameter> BindParameter(const Scenario& base, const std::string& name, std::string* error) {
  error->clear();
  BoundParameter bound;
  std::string pattern;
  if (name.starts_with(kPlannerOptionPrefix)) {  // "planner.options.<key>": its index among the planner's options
    const std::string key = name.substr(std::string_view(kPlannerOptionPrefix).size());
    const std::vector<std::pair<std::string, double>>& options = base.planner.options;
    const auto found = std::find_if(options.begin(), options.end(), [&key](const auto& option) { return option.first == key; });
    if (found == options.end()) {
      std::string known;
      for (const auto& [option, value] : options) known += (known.empty() ? "" : ", ") + option;
      *error = fmt::format("planner '{}' has no option '{}' ({})", base.planner.name, key,
                           known.empty() ? "it has none" : "its options: " + known);
      return std::nullopt;
    }
    bound.index = found - options.begin();
    pattern = kPlannerOptionPattern;
  } else if (!Normalise(name, &pattern, &bound.index, error)) {
    return std::nullopt;
  }
  bound.spec = SpecOfPattern(pattern);
  if (bound.spec == nullptr) return *error = "no such parameter (dasr run --list-parameters lists them)", std::nullopt;
  bound.name = name;
  TrialEdit edit(base);
  const Found found = Resolve(*bound.spec, bound.index, &edit, error);
  if (!found) return std::nullopt;
  bound.size = static_cast<int>(ReadTarget(*found).size());
  if (bound.spec->size != 0 && bound.size != bound.spec->size) {
    throw std::logic_error(fmt::format("parameter table: {} has size {}, not {}", name, bound.size, bound.spec->size));
  }
  return bound;
}

TrialEdit::TrialEdit(const Scenario& base)
    : scenario(base),
      robot(base.robot->params()),
      plant_robot(base.plant_robot->params()),
      shared_robot_(base.robot == base.plant_robot),
      base_robot_(base.robot->params()),
      base_plant_robot_(base.plant_robot->params()) {}

Eigen::VectorXd TrialEdit::Read(const BoundParameter& parameter) { return ReadTarget(parameter.Locate(this)); }

void TrialEdit::Apply(const BoundParameter& parameter, const Eigen::VectorXd& value) {
  WriteTarget(parameter.Locate(this), value);
  if (parameter.spec->model == ParameterModel::kRobot) robot_edits_.emplace_back(parameter, value);
  if (parameter.spec->model == ParameterModel::kPlantRobot) plant_edits_.emplace_back(parameter, value);
}

bool TrialEdit::Build(Scenario* result, std::string* why) const {
  Scenario& out = *result;
  out = scenario;
  if (robot_edits_.empty() && plant_edits_.empty()) return true;  // the base robots, shared as they were
  // Robot edits first, on the planner's robot and (one-robot scenarios) on the plant's; then the
  // plant's own edits, so that a plant_robot.* value wins over a robot.* one.
  RobotParams planner = base_robot_, plant = shared_robot_ ? base_robot_ : base_plant_robot_;
  std::string error;
  for (const auto& [parameter, value] : robot_edits_) {
    WriteTarget(*parameter.spec->in_robot(planner, parameter.index, &error), value);
    if (shared_robot_) WriteTarget(*parameter.spec->in_robot(plant, parameter.index, &error), value);
  }
  for (const auto& [parameter, value] : plant_edits_) WriteTarget(*parameter.spec->in_robot(plant, parameter.index, &error), value);
  if (!ValidRobot(planner, "robot", why) || !ValidRobot(plant, "plant_robot", why)) return false;
  out.robot = std::make_shared<const Robot>(planner);
  out.plant_robot = shared_robot_ && plant_edits_.empty() ? out.robot : std::make_shared<const Robot>(plant);
  return true;
}

Eigen::VectorXd ReadTarget(const ParameterTarget& target) {
  return std::visit(
      [](auto* p) -> Eigen::VectorXd {
        using T = std::remove_pointer_t<decltype(p)>;
        if constexpr (std::is_same_v<T, double>) {
          return Eigen::VectorXd::Constant(1, *p);
        } else {
          return Eigen::Map<const Eigen::VectorXd>(p->data(), p->size());
        }
      },
      target);
}

void WriteTarget(const ParameterTarget& target, const Eigen::VectorXd& value) {
  std::visit(
      [&value](auto* p) {
        using T = std::remove_pointer_t<decltype(p)>;
        if constexpr (std::is_same_v<T, double>) {
          *p = value[0];
        } else {
          Eigen::Map<Eigen::VectorXd>(p->data(), p->size()) = value;
        }
      },
      target);
}

}  // namespace dasr
