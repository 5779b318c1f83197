#pragma once

#include <memory>
#include <string>

#include "plant/plant.h"
#include "robot/robot.h"
#include "robot/state.h"

struct mjModel_;
struct mjData_;

namespace dasr {

/// The robot as a MuJoCo 2.2.2 MJCF model, generated from its parameters with no use of dasr's
/// kinematics: a free base body (its frame B, origin at C0), one nested body per link with a hinge
/// about the link's axis at the joint, zero gravity, no geoms (so no contacts). Each wheel is a child
/// body of the base with a hinge about its axis and a rotor inertia that is subtracted from the
/// base's, so that the locked system has exactly the robot's mass properties. Body and joint names:
/// "base", "a1".."a<n_a>", "b1".."b<n_b>", "w1"..; the site "ee" is the end-effector. Degrees of
/// freedom come in dasr's order, with the free joint's angular velocity in B (MuJoCo's layout).
std::string MujocoModelXml(const Robot& robot);

/// The same model with the dynamic plant's actuators and integration: a velocity servo per joint
/// (kv = servo.gain, |tau| <= joint_torque_limit) and per wheel (wheel_gain, wheel_torque_limit), in
/// that order; each joint's armature rotor_inertia * gear_ratio^2 [kg m^2]; the integrator and the
/// time step `timestep` [s].
std::string MujocoModelXml(const Robot& robot, const ServoOptions& servo, double timestep);

/// Writes `state` into a qpos of that model: [p_NC0; q_NB as w x y z; theta_a; theta_b]; the wheels'
/// angles after them are left as they are.
void SetMujocoPositions(const RobotState& state, double* qpos);

/// A compiled model and its data, freed together.
struct MujocoModel {
  std::unique_ptr<mjModel_, void (*)(mjModel_*)> model;
  std::unique_ptr<mjData_, void (*)(mjData_*)> data;
};

/// Compiles `xml` in memory (MuJoCo's virtual file system; the compiler runs under a process-wide
/// lock). Throws InputError with MuJoCo's message, naming `what`, if it rejects the model.
MujocoModel CompileMujocoModel(const std::string& xml, const std::string& what);

}  // namespace dasr
