#include "plant/dynamic_plant.h"

#include <mujoco/mujoco.h>

#include <cmath>
#include <fmt/format.h>
#include <mutex>

#include "common/input_error.h"
#include "robot/momentum.h"

namespace dasr {
namespace {

constexpr int kBaseBody = 1;  // the model's first body after the world

const char* WarningName(int i) {
  switch (i) {
    case mjWARN_INERTIA: return "singular inertia matrix (mjWARN_INERTIA)";
    case mjWARN_BADQPOS: return "bad number in qpos (mjWARN_BADQPOS)";
    case mjWARN_BADQVEL: return "bad number in qvel (mjWARN_BADQVEL)";
    case mjWARN_BADQACC: return "bad number in qacc (mjWARN_BADQACC)";
    case mjWARN_BADCTRL: return "bad number in ctrl (mjWARN_BADCTRL)";
    default: return "warning";
  }
}

// MuJoCo prints its warnings to stdout; the plant reads them from mjData and reports them per trial.
void SilenceMujocoWarnings() {
  static std::once_flag once;
  std::call_once(once, [] { mju_user_warning = [](const char*) {}; });
}

}  // namespace

DynamicPlant::DynamicPlant(const Robot& robot, PlantOptions options, const RobotState& initial, const Vector6d& F0)
    : robot_(robot),
      options_(std::move(options)),
      mj_{{nullptr, mj_deleteModel}, {nullptr, mj_deleteData}},
      n_a_(robot.num_joints(ArmId::kMission)),
      n_b_(robot.num_joints(ArmId::kBalance)),
      n_w_(robot.num_wheels()),
      state_(initial),
      F_(F0),
      velocity_(RobotVelocity::Zero(robot)),
      set_points_(RobotVelocity::Zero(robot)),
      set_point_(Eigen::VectorXd::Zero(n_a_ + n_b_ + n_w_)),
      implicit_servos_(options_.servo.integrator == Integrator::kImplicit),
      kin_(robot),
      noise_(options_.noise_seed, "plant.noise") {
  std::string why;
  if (!options_.IsValid(&why)) throw InputError("plant: " + why);
  SilenceMujocoWarnings();
  mj_ = CompileMujocoModel(MujocoModelXml(robot, options_.servo, 1e-3), "the dynamic plant's model of robot " + robot.name());
  const mjModel* m = mj_.model.get();
  mjData* d = mj_.data.get();
  const int n = n_a_ + n_b_ + n_w_;
  if (m->nq != 7 + n || m->nv != 6 + n || m->nu != n) throw InputError("the dynamic plant's model has unexpected sizes");
  units_ = Eigen::VectorXd::Zero(n * m->nv);  // motor u's unit vector on its degree of freedom 6 + u
  for (int u = 0; u < n; ++u) units_[u * m->nv + 6 + u] = 1.0;
  solved_.resize(n * m->nv);
  inverse_inertia_.resize(n);

  state_.q_NB.normalize();
  SetMujocoPositions(state_, d->qpos);
  // At rest in the joints, the base moves with the initial momentum (eq. 6).
  ComputeKinematics(robot_, state_, &kin_);
  const Vector6d V0 = BaseVelocity(kin_, F_, velocity_);
  const Eigen::Vector3d w_B = kin_.R_NB.transpose() * V0.tail<3>();
  for (int i = 0; i < 3; ++i) {
    d->qvel[i] = V0[i];
    d->qvel[3 + i] = w_B[i];
  }
  ReadState();
}

void DynamicPlant::ReadState() {
  const mjModel* m = mj_.model.get();
  mjData* d = mj_.data.get();
  state_.p_NC0 = Eigen::Vector3d(d->qpos[0], d->qpos[1], d->qpos[2]);
  state_.q_NB = Eigen::Quaterniond(d->qpos[3], d->qpos[4], d->qpos[5], d->qpos[6]).normalized();
  for (int i = 0; i < n_a_; ++i) state_.theta_a[i] = d->qpos[7 + i];
  for (int i = 0; i < n_b_; ++i) state_.theta_b[i] = d->qpos[7 + n_a_ + i];
  ComputeKinematics(robot_, state_, &kin_);
  velocity_.V0.head<3>() = Eigen::Vector3d(d->qvel[0], d->qvel[1], d->qvel[2]);
  velocity_.V0.tail<3>() = kin_.R_NB * Eigen::Vector3d(d->qvel[3], d->qvel[4], d->qvel[5]);
  for (int i = 0; i < n_a_; ++i) velocity_.theta_dot_a[i] = d->qvel[6 + i];
  for (int i = 0; i < n_b_; ++i) velocity_.theta_dot_b[i] = d->qvel[6 + n_a_ + i];
  for (int k = 0; k < n_w_; ++k) velocity_.wheel_speeds[k] = d->qvel[6 + n_a_ + n_b_ + k];
  // MuJoCo's own positions and velocities at this state (mj_step leaves them at the last step's start).
  mj_kinematics(m, d);
  mj_comPos(m, d);
  mj_comVel(m, d);
  mj_subtreeVel(m, d);
  // (M^-1)_uu of each motor's joint at this state, for the next period's limit decisions (only the
  // implicit integrator's, and only with a limit).
  const ServoOptions& servo = options_.servo;
  if (!implicit_servos_ || (servo.joint_torque_limit == 0.0 && servo.wheel_torque_limit == 0.0)) return;
  mj_crb(m, d);
  mj_factorM(m, d);
  mj_solveM(m, d, solved_.data(), units_.data(), m->nu);
  for (int u = 0; u < m->nu; ++u) inverse_inertia_[u] = solved_[u * m->nv + 6 + u];
}

bool DynamicPlant::Substep(double t, double dt) {
  mjModel* m = mj_.model.get();
  mjData* d = mj_.data.get();
  m->opt.timestep = dt;
  const Vector6d wrench = DisturbanceWrenchAt(options_.disturbances, t + 0.5 * dt);
  for (int i = 0; i < 6; ++i) d->xfrc_applied[6 * kBaseBody + i] = wrench[i];  // [force; torque] at the body's centre of mass
  // The motors. MuJoCo 2.2.2 clamps a velocity servo's force at its forcerange, but its implicit
  // integrator still differentiates the unclamped servo, as if a motor at its limit had a damping kv
  // it does not have (fixed upstream only in 2026): it would slow a saturated joint by 1 + kv h / I.
  // So under the implicit integrator each motor is, for this step, either the servo, or, when the
  // torque the implicit servo would reach at the step's end, kv e / (1 + kv h (M^-1)_uu) with e the
  // rate error at its start, exceeds the limit, the limit as a constant torque (no derivative). The
  // explicit integrators take no derivative: MuJoCo's own clamp, at every RK4 stage, serves them.
  const bool implicit = implicit_servos_;
  bool limited = false;
  for (int u = 0; u < m->nu; ++u) {
    const bool joint = u < n_a_ + n_b_;
    const double limit = joint ? options_.servo.joint_torque_limit : options_.servo.wheel_torque_limit;
    const double kv = joint ? options_.servo.gain : options_.servo.wheel_gain;
    const double error = set_point_[u] - d->qvel[6 + u];
    const double torque = implicit ? kv * error / (1.0 + kv * dt * inverse_inertia_[u]) : kv * error;
    const bool at_limit = limit > 0.0 && std::abs(torque) > limit;
    limited = limited || at_limit;
    if (!implicit) continue;
    m->actuator_gainprm[u * mjNGAIN] = at_limit ? 1.0 : kv;  // force = gain ctrl + bias_2 qvel
    m->actuator_biasprm[u * mjNBIAS + 2] = at_limit ? 0.0 : -kv;
    d->ctrl[u] = at_limit ? std::copysign(limit, error) : set_point_[u];
  }
  if (limited) torque_limited_s_ += dt;
  const Eigen::Vector3d p_before(d->qpos[0], d->qpos[1], d->qpos[2]);
  for (int i = 0; i < mjNWARNING; ++i) d->warning[i].number = 0;  // a reset zeroes them too: count afresh
  mj_step(m, d);
  if (wrench.squaredNorm() > 0.0) {
    const Eigen::Vector3d p_mid = 0.5 * (p_before + Eigen::Vector3d(d->qpos[0], d->qpos[1], d->qpos[2]));
    F_.head<3>() += dt * wrench.head<3>();
    F_.tail<3>() += dt * (wrench.tail<3>() + p_mid.cross(wrench.head<3>()));  // torque about N's origin
  }
  for (int i = 0; i < mjNWARNING; ++i) {
    if (d->warning[i].number > 0) {
      failure_ = fmt::format("MuJoCo {} at t = {:.4f} s", WarningName(i), t);
      return false;
    }
  }
  return true;
}

void DynamicPlant::Step(const Eigen::VectorXd& theta_dot_a, const Eigen::VectorXd& theta_dot_b,
                        const Eigen::VectorXd& wheel_speeds, double h) {
  const ShapedRates shaped = ShapeRates(options_, theta_dot_a, theta_dot_b, wheel_speeds, h, &set_points_);
  joint_rate_limited_ = shaped.joint_rate_limited;
  wheel_speed_limited_ = shaped.wheel_speed_limited;
  for (int i = 0; i < n_a_; ++i) set_point_[i] = set_points_.theta_dot_a[i];
  for (int i = 0; i < n_b_; ++i) set_point_[n_a_ + i] = set_points_.theta_dot_b[i];
  for (int k = 0; k < n_w_; ++k) set_point_[n_a_ + n_b_ + k] = set_points_.wheel_speeds[k];
  mjData* d = mj_.data.get();
  if (!implicit_servos_) {
    for (int u = 0; u < mj_.model->nu; ++u) d->ctrl[u] = set_point_[u];
  }
  torque_limited_s_ = 0.0;
  if (!failure_.empty()) return;  // MuJoCo reset its state: nothing after it can be trusted

  const double t_start = time_, t_end = static_cast<double>(steps_ + 1) * h;
  const int n = options_.servo.substeps;
  bool ok = true;
  for (int k = 0; k < n && ok; ++k) {
    const double t1 = k + 1 == n ? t_end : t_start + (t_end - t_start) * (k + 1) / n;
    double t = t_start + (t_end - t_start) * k / n;
    while (t < t1 && ok) {
      const double t_next = NextPulseEdge(options_.disturbances, t, t1);  // split the step at a pulse's edges
      ok = Substep(t, t_next - t);
      t = t_next;
    }
  }
  ++steps_;
  time_ = t_end;
  ReadState();
}

void DynamicPlant::Measure(PlantMeasurement* out) const {
  dasr::Measure(options_, noise_, steps_, state_, kin_, velocity_.V0, out);
}

Vector6d DynamicPlant::MujocoMomentum() const {
  const mjModel* m = mj_.model.get();
  const mjData* d = mj_.data.get();
  const Eigen::Map<const Eigen::Vector3d> v_com(d->subtree_linvel + 3 * kBaseBody);
  const Eigen::Map<const Eigen::Vector3d> L_com(d->subtree_angmom + 3 * kBaseBody);
  const Eigen::Map<const Eigen::Vector3d> p_com(d->subtree_com + 3 * kBaseBody);
  Vector6d F;
  F.head<3>() = m->body_subtreemass[kBaseBody] * v_com;
  F.tail<3>() = L_com + p_com.cross(F.head<3>());
  return F;
}

double DynamicPlant::MomentumResidual(double* largest_body_momentum) const {
  if (largest_body_momentum != nullptr) {
    const mjModel* m = mj_.model.get();
    double largest = 0.0;
    for (int b = kBaseBody; b < m->nbody; ++b) {
      mjtNum v[6];  // [angular; linear] at the body's centre of mass, in N
      mj_objectVelocity(m, mj_.data.get(), mjOBJ_BODY, b, v, 0);
      largest = std::max(largest, m->body_mass[b] * Eigen::Map<const Eigen::Vector3d>(v + 3).norm());
    }
    *largest_body_momentum = largest;
  }
  return (MujocoMomentum() - F_).norm();
}

}  // namespace dasr
