#include "campaign/parameters.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdlib>
#include <regex>
#include <stdexcept>

namespace dasr {

TrialEdit::TrialEdit(const Scenario& base)
    : scenario(base),
      robot(base.robot->params()),
      plant_robot(base.plant_robot->params()),
      shared_robot(base.robot == base.plant_robot),
      base_robot_(base.robot->params()),
      base_plant_robot_(base.plant_robot->params()) {}

void TrialEdit::Apply(const std::string& name, const Eigen::VectorXd& value) {
  ParameterTarget target;
  std::string error;
  if (!LocateParameter(this, name, &target, &error)) throw std::logic_error("unbound parameter " + name);
  WriteTarget(target, value);
  if (name.rfind("robot.", 0) == 0) robot_edits_.emplace_back(name, value);
  if (name.rfind("plant_robot.", 0) == 0) plant_edits_.emplace_back(name, value);
}

namespace {

bool ValidRobot(const RobotParams& p, const char* which, std::string* why) {
  auto inertia_ok = [](const Eigen::Matrix3d& I) {
    if (!I.allFinite()) return false;
    const Eigen::Vector3d l = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I).eigenvalues();
    return l[0] > 0 && l[0] + l[1] >= l[2] * (1 - 1e-12);
  };
  if (!(p.base_mass > 0) || !std::isfinite(p.base_mass) || !inertia_ok(p.base_inertia)) {
    *why = std::string(which) + ": base mass or inertia not physical";
    return false;
  }
  for (const ArmParams* arm : {&p.mission_arm, &p.balance_arm}) {
    for (const LinkParams& l : arm->links) {
      if (!(l.mass > 0) || !std::isfinite(l.mass) || !inertia_ok(l.inertia) || !l.a.allFinite() || !l.b.allFinite()) {
        *why = std::string(which) + ": a link's mass, inertia or vectors not physical";
        return false;
      }
    }
  }
  for (const WheelParams& w : p.wheels) {
    if (!(w.spin_inertia > 0)) return *why = std::string(which) + ": a wheel's spin inertia <= 0", false;
  }
  return true;
}

}  // namespace

bool TrialEdit::Build(Scenario* result, std::string* why) const {
  Scenario& out = *result;
  out = scenario;
  if (robot_edits_.empty() && plant_edits_.empty()) return true;  // the base robots, shared as they were
  TrialEdit scratch(scenario);
  scratch.robot = base_robot_;
  scratch.plant_robot = shared_robot ? base_robot_ : base_plant_robot_;
  ParameterTarget target;
  std::string error;
  for (const auto& [name, value] : robot_edits_) {
    LocateParameter(&scratch, name, &target, &error);
    WriteTarget(target, value);
    if (shared_robot) {  // the same edit on the plant's copy
      LocateParameter(&scratch, "plant_" + name, &target, &error);
      WriteTarget(target, value);
    }
  }
  for (const auto& [name, value] : plant_edits_) {
    LocateParameter(&scratch, name, &target, &error);
    WriteTarget(target, value);
  }
  if (!ValidRobot(scratch.robot, "robot", why) || !ValidRobot(scratch.plant_robot, "plant_robot", why)) return false;
  out.robot = std::make_shared<const Robot>(scratch.robot);
  out.plant_robot = shared_robot && plant_edits_.empty() ? out.robot : std::make_shared<const Robot>(scratch.plant_robot);
  return true;
}

namespace {

// Splits "links[2]" into ("links", 2); returns -1 as the index if there is none.
bool Field(const std::string& part, std::string* name, int* index) {
  static const std::regex pattern(R"(^([a-z_0-9]+)(\[([0-9]+)\])?$)", std::regex::icase);
  std::smatch m;
  if (!std::regex_match(part, m, pattern)) return false;
  *name = m[1];
  *index = m[3].matched ? std::atoi(m[3].str().c_str()) : -1;
  return true;
}

bool LocateInRobot(RobotParams* p, const std::vector<std::string>& parts, std::size_t i, ParameterTarget* t,
                   std::string* error) {
  std::string name;
  int index = -1;
  if (i >= parts.size() || !Field(parts[i], &name, &index)) return false;
  const std::string rest = i + 1 < parts.size() ? parts[i + 1] : "";
  const bool last = i + 2 == parts.size();
  if (name == "base" && index < 0 && last) {
    if (rest == "mass_kg") return *t = &p->base_mass, true;
    if (rest == "inertia_kgm2") return *t = &p->base_inertia, true;
    return false;
  }
  if ((name == "mission_arm" || name == "balance_arm") && index < 0) {
    ArmParams& arm = name == "mission_arm" ? p->mission_arm : p->balance_arm;
    if (last && rest == "b0_m") return *t = &arm.b0, true;
    std::string link_field;
    int link = -1;
    if (!Field(rest, &link_field, &link) || link_field != "links" || i + 3 != parts.size()) return false;
    if (link < 0 || link >= static_cast<int>(arm.links.size())) {
      *error = "the arm has links[0] to links[" + std::to_string(arm.links.size() - 1) + "]";
      return false;
    }
    LinkParams& l = arm.links[link];
    const std::string& leaf = parts[i + 2];
    if (leaf == "mass_kg") return *t = &l.mass, true;
    if (leaf == "inertia_kgm2") return *t = &l.inertia, true;
    if (leaf == "a_m") return *t = &l.a, true;
    if (leaf == "b_m") return *t = &l.b, true;
    return false;
  }
  if (name == "wheels" && index >= 0 && last && rest == "spin_inertia_kgm2") {
    if (index >= static_cast<int>(p->wheels.size())) return *error = "no such wheel", false;
    return *t = &p->wheels[index].spin_inertia, true;
  }
  return false;
}

}  // namespace

bool LocateParameter(TrialEdit* e, const std::string& name, ParameterTarget* t, std::string* error) {
  std::vector<std::string> parts;
  for (std::size_t start = 0;;) {
    const std::size_t dot = name.find('.', start);
    parts.push_back(name.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  error->clear();
  std::string head;
  int index = -1;
  bool found = false;
  if (!Field(parts[0], &head, &index)) {
    found = false;
  } else if (head == "robot" && index < 0) {
    found = LocateInRobot(&e->robot, parts, 1, t, error);
  } else if (head == "plant_robot" && index < 0) {
    found = LocateInRobot(&e->plant_robot, parts, 1, t, error);
  } else if (head == "planner" && index < 0 && parts.size() == 2) {
    PlannerOptions& p = e->scenario.planner;
    if (parts[1] == "k_e_per_s") *t = &p.k_e, found = true;
    if (parts[1] == "k_0_per_s") *t = &p.k_0, found = true;
    if (parts[1] == "xi") *t = &p.xi, found = true;
    if (parts[1] == "lambda_m") *t = &p.lambda_m, found = true;
  } else if (head == "plant" && index < 0 && parts.size() == 2) {
    PlantOptions& p = e->scenario.plant;
    if (parts[1] == "joint_rate_limit_rad_s") *t = &p.joint_rate_limit, found = true;
    if (parts[1] == "wheel_speed_limit_rad_s") *t = &p.wheel_speed_limit, found = true;
    if (parts[1] == "actuator_time_constant_s") *t = &p.actuator_time_constant, found = true;
    if (parts[1] == "base_position_noise_m") *t = &p.base_position_noise, found = true;
    if (parts[1] == "base_attitude_noise_rad") *t = &p.base_attitude_noise, found = true;
    if (parts[1] == "ee_position_noise_m") *t = &p.ee_position_noise, found = true;
    if (parts[1] == "ee_attitude_noise_rad") *t = &p.ee_attitude_noise, found = true;
  } else if (head == "disturbances" && index >= 0 && parts.size() == 2) {
    auto& list = e->scenario.plant.disturbances;
    if (index >= static_cast<int>(list.size())) {
      *error = "the scenario has " + std::to_string(list.size()) + " disturbances";
    } else {
      Disturbance& d = list[index];
      if (parts[1] == "start_s") *t = &d.start, found = true;
      if (parts[1] == "duration_s") *t = &d.duration, found = true;
      if (parts[1] == "linear_impulse_Ns") *t = &d.linear_impulse, found = true;
      if (parts[1] == "angular_impulse_Nms") *t = &d.angular_impulse, found = true;
    }
  } else if (head == "path" && index < 0) {
    if (parts.size() == 2 && parts[1] == "duration_s") *t = &e->scenario.path_duration, found = true;
    if (parts.size() == 3 && parts[1] == "goal") {
      std::string leaf;
      int k = -1;
      if (Field(parts[2], &leaf, &k) && leaf == "mission_arm_joints_rad" && e->scenario.goal.from_joints) {
        Eigen::VectorXd& q = e->scenario.goal.mission_arm_joints;
        if (k < 0) *t = &q, found = true;
        else if (k < q.size()) *t = &q[k], found = true;
      }
      if (parts[2] == "turn_angle_rad") *t = &e->scenario.goal.turn_angle, found = true;
      if (parts[2] == "crossing_family" && e->scenario.goal.from_joints) *t = &e->scenario.goal.crossing_family, found = true;
      if (parts[2] == "crossing_offset_rad" && e->scenario.goal.from_joints) *t = &e->scenario.goal.crossing_offset, found = true;
    }
  } else if (head == "initial_state" && index < 0 && parts.size() == 2) {
    std::string leaf;
    int k = -1;
    if (Field(parts[1], &leaf, &k) && k >= 0) {
      Eigen::VectorXd* q = leaf == "mission_arm_joints_rad"   ? &e->scenario.initial.theta_a
                           : leaf == "balance_arm_joints_rad" ? &e->scenario.initial.theta_b
                                                              : nullptr;
      if (q != nullptr && k < q->size()) *t = &(*q)[k], found = true;
    }
    if (parts[1] == "base_position_m") *t = &e->scenario.initial.p_NC0, found = true;
  }
  if (!found && error->empty()) *error = "no such parameter";
  return found;
}

std::string ParameterDimension(const std::string& name) {
  std::string leaf = name;
  if (const std::size_t bracket = leaf.rfind('['); bracket != std::string::npos && leaf.back() == ']') {
    leaf = leaf.substr(0, bracket);
  }
  auto leaf_ends = [&leaf](const char* suffix) {
    const std::string s(suffix);
    return leaf.size() >= s.size() && leaf.compare(leaf.size() - s.size(), s.size(), s) == 0;
  };
  if (leaf_ends("_kgm2")) return "inertia";
  if (leaf_ends("_rad_s")) return "angular_rate";
  if (leaf_ends("_per_s")) return "rate";
  if (leaf_ends("_Nms")) return "angular_momentum";
  if (leaf_ends("_Ns")) return "momentum";
  if (leaf_ends("_kg")) return "mass";
  if (leaf_ends("_rad")) return "angle";
  if (leaf_ends("_m")) return "length";
  if (leaf_ends("_s")) return "time";
  return "1";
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
