#include "plant/plant.h"

#include <cmath>

#include "plant/dynamic_plant.h"
#include "plant/kinematic_plant.h"

namespace dasr {

bool PlantOptions::IsValid(std::string* why) const {
  auto fail = [why](const std::string& message) {
    if (why != nullptr) *why = message;
    return false;
  };
  for (double x : {joint_rate_limit, wheel_speed_limit, actuator_time_constant, base_position_noise,
                   base_attitude_noise, ee_position_noise, ee_attitude_noise}) {
    if (!(x >= 0.0) || !std::isfinite(x)) return fail("limits, time constants and noise levels must be finite and >= 0");
  }
  for (const Disturbance& d : disturbances) {
    if (!(d.duration > 0.0) || !std::isfinite(d.start) || !d.linear_impulse.allFinite() ||
        !d.angular_impulse.allFinite()) {
      return fail("a disturbance needs a finite start, a duration > 0 and finite impulses");
    }
  }
  if (model == PlantModel::kDynamic) {
    const ServoOptions& s = servo;
    for (double x : {s.gain, s.wheel_gain, s.gear_ratio}) {
      if (!(x > 0.0) || !std::isfinite(x)) return fail("servo gains and the gear ratio must be finite and > 0");
    }
    for (double x : {s.joint_torque_limit, s.wheel_torque_limit, s.rotor_inertia}) {
      if (!(x >= 0.0) || !std::isfinite(x)) return fail("torque limits and the rotor inertia must be finite and >= 0");
    }
    if (s.gain > ServoOptions::kMaxGain || s.wheel_gain > ServoOptions::kMaxGain) {
      return fail("servo gains must be at most 1e9 N m s/rad");
    }
    if (s.joint_torque_limit > ServoOptions::kMaxTorque || s.wheel_torque_limit > ServoOptions::kMaxTorque) {
      return fail("torque limits must be at most 1e6 N m");
    }
    if (!(s.rotor_inertia * s.gear_ratio * s.gear_ratio <= ServoOptions::kMaxArmature)) {
      return fail("the reflected rotor inertia rotor_inertia gear_ratio^2 must be at most 1e3 kg m^2");
    }
    if (s.substeps < 1 || s.substeps > ServoOptions::kMaxSubsteps) {
      return fail("substeps must be in [1, " + std::to_string(ServoOptions::kMaxSubsteps) + "]");
    }
  }
  return true;
}

const char* ToString(PlantModel model) { return model == PlantModel::kKinematic ? "kinematic" : "dynamic"; }

const char* ToString(Integrator integrator) {
  switch (integrator) {
    case Integrator::kEuler: return "euler";
    case Integrator::kRk4: return "rk4";
    case Integrator::kImplicit: return "implicit";
  }
  return "?";
}

const std::string& Plant::failure() const {
  static const std::string kNone;
  return kNone;
}

bool Plant::H0_singular() const {
  const Kinematics& kin = kinematics();
  const double norm1 = kin.I_Scm_N.cwiseAbs().colwise().sum().maxCoeff();
  const double inverse_norm1 = kin.I_Scm_N_inverse.cwiseAbs().colwise().sum().maxCoeff();
  return !(1.0 / (norm1 * inverse_norm1) > 1e-14);  // NaN too
}

std::unique_ptr<Plant> MakePlant(const Robot& robot, const PlantOptions& options, const RobotState& initial,
                                 const Vector6d& F0) {
  if (options.model == PlantModel::kDynamic) return std::make_unique<DynamicPlant>(robot, options, initial, F0);
  return std::make_unique<KinematicPlant>(robot, options, initial, F0);
}

namespace {

// Saturates each entry at +-limit (0: no limit); returns whether any entry was cut.
bool Saturate(double limit, Eigen::VectorXd* x) {
  if (limit <= 0.0) return false;
  bool cut = false;
  for (Eigen::Index i = 0; i < x->size(); ++i) {
    if (std::abs((*x)[i]) > limit) {
      (*x)[i] = std::copysign(limit, (*x)[i]);
      cut = true;
    }
  }
  return cut;
}

}  // namespace

ShapedRates ShapeRates(const PlantOptions& options, const Eigen::VectorXd& theta_dot_a,
                       const Eigen::VectorXd& theta_dot_b, const Eigen::VectorXd& wheel_speeds, double h,
                       RobotVelocity* applied) {
  const double blend = options.actuator_time_constant > 0.0 ? 1.0 - std::exp(-h / options.actuator_time_constant) : 1.0;
  applied->theta_dot_a += blend * (theta_dot_a - applied->theta_dot_a);
  applied->theta_dot_b += blend * (theta_dot_b - applied->theta_dot_b);
  applied->wheel_speeds += blend * (wheel_speeds - applied->wheel_speeds);
  ShapedRates out;
  out.joint_rate_limited = Saturate(options.joint_rate_limit, &applied->theta_dot_a);
  out.joint_rate_limited = Saturate(options.joint_rate_limit, &applied->theta_dot_b) || out.joint_rate_limited;
  out.wheel_speed_limited = Saturate(options.wheel_speed_limit, &applied->wheel_speeds);
  return out;
}

void Measure(const PlantOptions& options, const CounterRng& noise, std::int64_t steps, const RobotState& state,
             const Kinematics& kin, const Vector6d& V0, PlantMeasurement* out) {
  out->state = state;
  out->p_NE = kin.p_NE;
  out->q_NE = Eigen::Quaterniond(kin.R_NE);
  out->V0 = V0;
  const std::uint64_t c = static_cast<std::uint64_t>(steps) * 12;
  auto noise3 = [&noise](std::uint64_t counter, double sigma) {
    return Eigen::Vector3d(sigma * noise.Normal(counter), sigma * noise.Normal(counter + 1),
                           sigma * noise.Normal(counter + 2));
  };
  auto turn = [](const Eigen::Vector3d& rotation_vector, const Eigen::Quaterniond& q) {
    const double angle = rotation_vector.norm();
    if (angle == 0.0) return q;
    return (Eigen::Quaterniond(Eigen::AngleAxisd(angle, rotation_vector / angle)) * q).normalized();
  };
  if (options.base_position_noise > 0.0) out->state.p_NC0 += noise3(c, options.base_position_noise);
  if (options.base_attitude_noise > 0.0) out->state.q_NB = turn(noise3(c + 3, options.base_attitude_noise), out->state.q_NB);
  if (options.ee_position_noise > 0.0) out->p_NE += noise3(c + 6, options.ee_position_noise);
  if (options.ee_attitude_noise > 0.0) out->q_NE = turn(noise3(c + 9, options.ee_attitude_noise), out->q_NE);
}

double NextPulseEdge(const std::vector<Disturbance>& disturbances, double t, double t_end) {
  double t_next = t_end;
  for (const Disturbance& d : disturbances) {
    for (double edge : {d.start, d.start + d.duration}) {
      if (edge > t + 1e-12 && edge < t_next - 1e-12) t_next = edge;
    }
  }
  return t_next;
}

Vector6d DisturbanceWrenchAt(const std::vector<Disturbance>& disturbances, double t) {
  Vector6d w = Vector6d::Zero();  // [force; torque about C0], in N
  for (const Disturbance& d : disturbances) {
    if (t >= d.start && t < d.start + d.duration) {
      w.head<3>() += d.linear_impulse / d.duration;
      w.tail<3>() += d.angular_impulse / d.duration;
    }
  }
  return w;
}

}  // namespace dasr
