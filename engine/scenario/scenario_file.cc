#include "scenario/scenario_file.h"

#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <numbers>

#include "common/builtin_files.h"
#include "common/input_error.h"
#include "common/toml_reader.h"
#include "math/so3.h"
#include "path/singular_crossing.h"
#include "robot/robot_file.h"

namespace dasr {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

// The robot file named by `key`; its text is appended to `texts` (what a campaign's hash covers).
std::shared_ptr<const Robot> ReadRobot(TomlReader& root, const std::string& key, const std::string& source,
                                       std::vector<std::string>* texts) {
  const std::string robot_source = ResolveSource(source, root.String(key));
  try {
    return std::make_shared<const Robot>(LoadRobotSource(robot_source, texts));  // TOML, or URDF and its sidecar
  } catch (const InputError& e) {
    throw InputError(std::string(e.what()) + " (the robot file named by " + root.PathOf(key) + " in " + source + ")");
  }
}

void ReadGoal(TomlReader& t, PathGoal* goal) {
  if (t.Has("mission_arm_joints_rad")) {
    goal->from_joints = true;
    goal->mission_arm_joints = t.Vector("mission_arm_joints_rad");
    if (t.Has("crossing_family")) {
      const std::string family = t.Choice("crossing_family", {"none", "wrist", "elbow", "shoulder"});
      goal->crossing_family = static_cast<int>(SingularFamilyFromName(family));
      goal->crossing_offset = t.Number("crossing_offset_rad");
    }
    if (t.Has("turn_axis") || t.Has("turn_angle_rad")) {
      goal->turn_axis_E = t.Direction("turn_axis");
      goal->turn_angle = t.Number("turn_angle_rad");
    }
  } else {
    goal->from_joints = false;
    goal->p_NE = t.Vector3("position_m");
    const Eigen::VectorXd q = t.Vector("attitude_quaternion_wxyz", 4);
    if (!(q.norm() > 1e-9)) t.Fail("attitude_quaternion_wxyz", "must have non-zero length");
    goal->q_NE = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized();
  }
  t.Finish();
}

// [planner.options]: numbers for the options the planner declares (planner/controller.h).
void ReadPlannerOptions(TomlReader t, PlannerOptions* planner) {
  const PlannerDefinition& definition = FindPlanner(planner->name);
  for (const std::string& key : t.Keys()) {
    std::size_t i = 0;
    while (i < definition.options.size() && definition.options[i].name != key) ++i;
    if (i == definition.options.size()) {
      std::string known;
      for (const PlannerOptionSpec& o : definition.options) known += (known.empty() ? "" : ", ") + o.name;
      t.Fail(key, fmt::format("planner '{}' has no such option ({})", planner->name,
                              known.empty() ? "it has none" : "its options: " + known));
    }
    const PlannerOptionSpec& spec = definition.options[i];
    const double value = t.Number(key);
    if (value < spec.min || value > spec.max) {
      t.Fail(key, fmt::format("must be in [{}, {}]{}", spec.min, spec.max, spec.unit.empty() ? "" : " " + spec.unit));
    }
    planner->options[i].second = value;
  }
  t.Finish();
}

void ReadPlanner(TomlReader& t, Scenario* s) {
  const std::string name = t.Choice("name", PlannerOptions::Names());
  PlannerOptions base;
  if (t.Has("k_e_per_s")) base.k_e = t.NumberOrVector("k_e_per_s", 6);
  if (t.Has("k_0_per_s")) base.k_0 = t.NumberOrVector("k_0_per_s", 6);
  if ((base.k_e.array() < 0.0).any()) t.Fail("k_e_per_s", "gains must be >= 0");
  if ((base.k_0.array() < 0.0).any()) t.Fail("k_0_per_s", "gains must be >= 0");
  if (t.Has("xi")) base.xi = t.PositiveNumber("xi");
  if (t.Has("lambda_m")) base.lambda_m = t.NonNegativeNumber("lambda_m");
  if (t.Has("sdls_gamma_max_rad")) base.sdls_gamma_max = t.PositiveNumber("sdls_gamma_max_rad");
  if (t.Has("printed_sign_eq28")) base.printed_sign_eq28 = t.Boolean("printed_sign_eq28");
  if (t.Has("printed_sign_eq29")) base.printed_sign_eq29 = t.Boolean("printed_sign_eq29");
  s->planner = PlannerOptions::ForName(name, base);
  if (t.Has("options")) ReadPlannerOptions(t.Table("options"), &s->planner);
  if (t.Has("momentum")) {
    s->momentum = t.Choice("momentum", {"exact", "estimated"}) == "exact" ? MomentumKnowledge::kExact
                                                                          : MomentumKnowledge::kEstimated;
  }
  if (t.Has("momentum_filter_time_constant_s")) {
    s->momentum_filter_time_constant = t.NonNegativeNumber("momentum_filter_time_constant_s");
  }
  t.Finish();
}

}  // namespace

void ReadPlantTable(TomlReader& t, PlantOptions* p) {
  auto optional = [&t](const char* key, double* value, double scale = 1.0) {
    if (t.Has(key)) *value = t.NonNegativeNumber(key) * scale;
  };
  optional("joint_rate_limit_rad_s", &p->joint_rate_limit);
  optional("wheel_speed_limit_rad_s", &p->wheel_speed_limit);
  optional("actuator_time_constant_s", &p->actuator_time_constant);
  optional("base_position_noise_m", &p->base_position_noise);
  optional("base_attitude_noise_deg", &p->base_attitude_noise, kDegToRad);
  optional("ee_position_noise_m", &p->ee_position_noise);
  optional("ee_attitude_noise_deg", &p->ee_attitude_noise, kDegToRad);
  if (t.Has("noise_seed")) p->noise_seed = static_cast<std::uint64_t>(t.Integer("noise_seed", 0, std::numeric_limits<long long>::max()));
  if (t.Has("model")) p->model = t.Choice("model", {"kinematic", "dynamic"}) == "dynamic" ? PlantModel::kDynamic : PlantModel::kKinematic;
  static const char* const kServoKeys[] = {"servo_gain", "wheel_servo_gain", "joint_torque_limit_Nm", "wheel_torque_limit_Nm",
                                           "rotor_inertia_kgm2", "gear_ratio", "integrator", "substeps"};
  for (const char* key : kServoKeys) {
    if (p->model == PlantModel::kKinematic && t.Has(key)) t.Fail(key, "is a key of the dynamic plant: set model = \"dynamic\"");
  }
  ServoOptions& servo = p->servo;
  auto bounded = [&t](const char* key, double value, double max, const char* unit) {
    t.AtMost(key, value, max, unit);
    return value;
  };
  if (t.Has("servo_gain")) servo.gain = bounded("servo_gain", t.PositiveNumber("servo_gain"), ServoOptions::kMaxGain, "N m s/rad");
  if (t.Has("wheel_servo_gain")) {
    servo.wheel_gain = bounded("wheel_servo_gain", t.PositiveNumber("wheel_servo_gain"), ServoOptions::kMaxGain, "N m s/rad");
  }
  optional("joint_torque_limit_Nm", &servo.joint_torque_limit);
  optional("wheel_torque_limit_Nm", &servo.wheel_torque_limit);
  optional("rotor_inertia_kgm2", &servo.rotor_inertia);
  bounded("joint_torque_limit_Nm", servo.joint_torque_limit, ServoOptions::kMaxTorque, "N m");
  bounded("wheel_torque_limit_Nm", servo.wheel_torque_limit, ServoOptions::kMaxTorque, "N m");
  if (t.Has("gear_ratio")) servo.gear_ratio = t.PositiveNumber("gear_ratio");
  if (t.Has("rotor_inertia_kgm2") || t.Has("gear_ratio")) {
    bounded(t.Has("rotor_inertia_kgm2") ? "rotor_inertia_kgm2" : "gear_ratio", servo.rotor_inertia * servo.gear_ratio * servo.gear_ratio,
            ServoOptions::kMaxArmature, "kg m^2 as rotor_inertia_kgm2 gear_ratio^2");
  }
  if (t.Has("integrator")) {
    const std::string integrator = t.Choice("integrator", {"implicit", "rk4", "euler"});
    servo.integrator = integrator == "implicit" ? Integrator::kImplicit : integrator == "rk4" ? Integrator::kRk4 : Integrator::kEuler;
  }
  if (t.Has("substeps")) {
    servo.substeps = static_cast<int>(t.Integer("substeps", 1, ServoOptions::kMaxSubsteps, "MuJoCo steps per control period"));
  }
  t.Finish();
}

namespace {

Disturbance ReadDisturbance(TomlReader& t) {
  Disturbance d;
  d.start = t.NonNegativeNumber("start_s");
  d.duration = t.PositiveNumber("duration_s");
  d.linear_impulse = t.Vector3("linear_impulse_Ns");
  d.angular_impulse = t.Vector3("angular_impulse_Nms");
  t.Finish();
  return d;
}

}  // namespace

Scenario ParseScenario(std::string_view text, const std::string& source) {
  TomlReader root = TomlReader::Parse(text, source);
  Scenario s;
  s.source = source;
  s.name = root.String("name");
  if (root.Has("description")) root.String("description");
  s.robot = ReadRobot(root, "robot", source, &s.robot_texts);
  s.plant_robot = root.Has("plant_robot") ? ReadRobot(root, "plant_robot", source, &s.robot_texts) : s.robot;
  s.control_period = root.PositiveNumber("control_period_s");
  s.horizon = root.PositiveNumber("horizon_s");
  if (s.horizon < s.control_period) root.Fail("horizon_s", "must be at least control_period_s");
  if (s.horizon / s.control_period > static_cast<double>(Scenario::kMaxSteps)) {
    root.Fail("horizon_s", "must be at most " + std::to_string(Scenario::kMaxSteps) + " control periods of control_period_s");
  }

  if (root.Has("initial_state")) {
    TomlReader init = root.Table("initial_state");
    const InitialStateParams p = ReadInitialState(init, s.robot->params());
    s.initial = RobotState{p.p_NC0, p.q_NB, p.theta_a, p.theta_b};
  } else {
    s.initial = RobotState::Initial(*s.robot);
  }
  if (root.Has("initial_momentum")) {
    TomlReader t = root.Table("initial_momentum");
    s.initial_momentum << t.Vector3("linear_Ns"), t.Vector3("angular_Nms");
    t.Finish();
  }
  {
    TomlReader path = root.Table("path");
    s.path_duration = path.PositiveNumber("duration_s");
    TomlReader goal = path.Table("goal");
    ReadGoal(goal, &s.goal);
    if (s.goal.from_joints && s.goal.mission_arm_joints.size() != s.robot->num_joints(ArmId::kMission)) {
      goal.Fail("mission_arm_joints_rad", "expected " + std::to_string(s.robot->num_joints(ArmId::kMission)) +
                                              " joint angles for the mission arm");
    }
    path.Finish();
  }
  {
    TomlReader planner = root.Table("planner");
    ReadPlanner(planner, &s);
  }
  if (root.Has("plant")) {
    TomlReader plant = root.Table("plant");
    ReadPlantTable(plant, &s.plant);
  }
  if (root.Has("disturbances")) {
    for (TomlReader& d : root.TableArray("disturbances")) s.plant.disturbances.push_back(ReadDisturbance(d));
  }
  if (root.Has("metrics")) {
    TomlReader t = root.Table("metrics");
    if (t.Has("base_hold_position_tolerance_m")) s.base_hold_position_tolerance = t.PositiveNumber("base_hold_position_tolerance_m");
    if (t.Has("base_hold_attitude_tolerance_deg")) {
      s.base_hold_attitude_tolerance = t.PositiveNumber("base_hold_attitude_tolerance_deg") * kDegToRad;
    }
    t.Finish();
  }
  root.Finish();
  std::string why;
  if (!s.IsValid(&why)) throw InputError(source + ": " + why);
  CheckPlannerAccepts(s);
  return s;
}

void CheckPlannerAccepts(const Scenario& s) {
  const auto refused = [&s](const std::string& why) {
    return InputError(fmt::format("{}: [planner]: planner '{}' refused this scenario: {}", s.source, s.planner.name, why));
  };
  try {  // a plug-in's factory may refuse its options: an input error at load, not a failure per trial
    MakeController(*s.robot, s.planner);
  } catch (const std::exception& e) {
    throw refused(e.what());
  } catch (...) {
    throw refused("its factory threw a non-standard exception");
  }
}

Scenario LoadScenario(const std::string& path_or_name) {
  const std::string source = SourceFor("campaigns/scenarios", path_or_name);
  return ParseScenario(ReadSource(source), source);
}

void DemandSeriesFits(const Scenario& scenario, const std::string& recorder) {
  const double steps = std::round(scenario.horizon / scenario.control_period);
  if (steps <= static_cast<double>(Scenario::kMaxSeriesSteps)) return;
  throw InputError(fmt::format("{}: {} has {:.0f} control periods (horizon_s {:g} / control_period_s {:g}); a time series holds at "
                               "most {}: shorten horizon_s or lengthen control_period_s",
                               recorder, scenario.source, steps, scenario.horizon, scenario.control_period, Scenario::kMaxSeriesSteps));
}

}  // namespace dasr
