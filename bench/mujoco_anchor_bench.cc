// The anchor beside dasr's own S1 figures (scenario_bench.cc): a resolved-rate planner loop built on
// MuJoCo 2.2.2, on the same robot S1 uses (engine/plant/mujoco_model.cc builds its model), tracking
// the same path. Per 1-ms control step: mj_forward, mj_jacSite (end-effector Jacobian), mj_fullM
// (mass matrix), the generalised Jacobian of the free-floating robot, a 6x6 SVD of it (Eigen's
// JacobiSVD) to solve the mission-arm rates, and mj_step with the RK4 integrator.
// bench_main.cc prints the ratio dasr / MuJoCo of the two loops after the benchmarks have run.
// Run: build/release/dasr_bench --benchmark_filter='S1ControlStep|Mujoco'
#include <benchmark/benchmark.h>
#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "path/line_slerp_path.h"
#include "path/pose.h"
#include "robot/kinematics.h"
#include "scenario/run_scenario.h"
#include "scenario/scenario_file.h"
#include "plant/mujoco_model.h"

namespace {

using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Vector6d = Eigen::Matrix<double, 6, 1>;
using RowMajor3Xd = Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor>;
using RowMajorXd = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// S1's robot as a MuJoCo model in S1's initial state, with the loop's buffers (sized once: no
// allocation inside a step, as in dasr's loop) and S1's desired path.
class MujocoPlannerLoop {
 public:
  explicit MujocoPlannerLoop(const dasr::Scenario& s1) : s1_(s1) {
    const dasr::Robot& robot = *s1.robot;
    dasr::MujocoModel compiled = dasr::CompileMujocoModel(dasr::MujocoModelXml(robot), "the anchor's model");
    model_.reset(compiled.model.release());
    model_->opt.timestep = s1.control_period;  // 1 ms: one mj_step per control period
    model_->opt.integrator = mjINT_RK4;
    data_.reset(mj_makeData(model_.get()));

    nv_ = model_->nv;
    na_ = robot.num_joints(dasr::ArmId::kMission);
    if (na_ != 6) throw std::runtime_error("the anchor's 6x6 SVD needs a 6-joint mission arm");
    ee_ = mj_name2id(model_.get(), mjOBJ_SITE, "ee");
    jacp_.resize(3, nv_);
    jacr_.resize(3, nv_);
    M_.resize(nv_, nv_);

    // S1's initial state (MuJoCo's qpos: base position, base quaternion w x y z, then the joints in
    // dasr's order, wheels at 0), at rest: zero momentum, as S1's `momentum = "exact"` (P = L = 0).
    mjData* d = data_.get();
    const dasr::RobotState& x0 = s1.initial;
    dasr::SetMujocoPositions(x0, d->qpos);
    mj_forward(model_.get(), d);
    qpos0_.assign(d->qpos, d->qpos + model_->nq);

    // The path from the initial end-effector pose, as in scenario_bench.cc.
    dasr::Kinematics kin(robot);
    dasr::ComputeKinematics(robot, x0, &kin);
    Eigen::Vector3d p_goal;
    Eigen::Quaterniond q_goal;
    dasr::ResolveGoal(s1, &p_goal, &q_goal);
    path_ = std::make_unique<dasr::LineSlerpPath>(kin.p_NE, Eigen::Quaterniond(kin.R_NE), p_goal, q_goal,
                                                  s1.path_duration);
  }

  // Back to S1's initial state at t = 0.
  void Reset() {
    mjData* d = data_.get();
    mj_resetData(model_.get(), d);
    mju_copy(d->qpos, qpos0_.data(), model_->nq);
    max_position_error_ = 0.0;
  }

  // One control period: measure, plan, and step the plant by one control period.
  void Step() {
    const mjModel* m = model_.get();
    mjData* d = data_.get();
    mj_forward(m, d);  // the measurement: kinematics at the period's start

    // End-effector pose and its pose-feedback twist V_d - J_e^-1 k_e e (path/pose.h), in N.
    const Eigen::Vector3d p_NE(d->site_xpos[3 * ee_], d->site_xpos[3 * ee_ + 1], d->site_xpos[3 * ee_ + 2]);
    const Eigen::Matrix3d R_NE = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->site_xmat + 9 * ee_);
    const Eigen::Quaterniond q_NE(R_NE);
    const dasr::PoseAndTwist desired = path_->At(d->time);
    max_position_error_ = std::max(max_position_error_, (p_NE - desired.p_NX).norm());
    Vector6d V_NE;
    V_NE << desired.v_NX, desired.w_NX;
    V_NE -= dasr::ErrorFeedbackTwist(R_NE, dasr::PoseError(p_NE, q_NE, desired), s1_.planner.k_e);

    // Site Jacobian [linear; angular] in N over MuJoCo's velocities (base: 6, mission arm: na, ...).
    mj_jacSite(m, d, jacp_.data(), jacr_.data(), ee_);
    Matrix6d J0, Jm;
    J0 << jacp_.leftCols<6>(), jacr_.leftCols<6>();
    Jm << jacp_.middleCols<6>(6), jacr_.middleCols<6>(6);
    // Free floating at zero momentum: the base's rows of M qdot = 0 give the base velocity
    // v0 = -M00^-1 M0m theta_dot_a (balance arm and wheels still), so the end-effector twist is
    // J* theta_dot_a with J* = Jm - J0 M00^-1 M0m, the generalised Jacobian.
    mj_fullM(m, M_.data(), d->qM);
    const Matrix6d M00 = M_.topLeftCorner<6, 6>();
    const Matrix6d M0m = M_.block<6, 6>(0, 6);
    const Matrix6d base_map = -M00.partialPivLu().solve(M0m);  // v0 = base_map * theta_dot_a
    const Matrix6d J_star = Jm + J0 * base_map;

    // Mission-arm rates by the SVD of J*: damped least squares, the damping scheduled on the
    // smallest singular value below S1's threshold xi up to S1's lambda_m.
    const Eigen::JacobiSVD<Matrix6d> svd(J_star, Eigen::ComputeFullU | Eigen::ComputeFullV);
    const double xi = s1_.planner.xi, lambda_m = s1_.planner.lambda_m;
    const double sigma_min = svd.singularValues()[5];
    const double lambda2 = sigma_min < xi ? lambda_m * lambda_m * (1.0 - (sigma_min / xi) * (sigma_min / xi)) : 0.0;
    // gain = sigma / (sigma^2 + lambda^2), one by one: the array expression trips GCC 12's
    // -Wmaybe-uninitialized inside Eigen at -O2 (the test preset's -Werror).
    Vector6d gain;
    for (int i = 0; i < 6; ++i) {
      const double s = svd.singularValues()[i];
      gain[i] = s / (s * s + lambda2);
    }
    const Vector6d theta_dot_a = svd.matrixV() * gain.asDiagonal() * (svd.matrixU().transpose() * V_NE);

    // The command. dasr's plant takes joint rates held over the period (an ideal velocity servo),
    // and the base moves so that momentum is conserved. The anchor does the same by writing qvel
    // directly: the mission arm's rates, the base velocity they imply (MuJoCo's free-joint layout:
    // linear in N, angular in B, as base_map gives it), balance arm and wheels at rest. Velocity
    // actuators would instead need gains (a servo lag dasr does not model), extra state in the MJCF
    // shared with the oracle test, and more work per step; writing qvel keeps the model the test
    // checks and the plant assumption dasr uses. Within the period the rates evolve freely (no
    // joint torque), a small departure from a held rate that does not change a step's cost.
    const Vector6d v0 = base_map * theta_dot_a;
    mju_zero(d->qvel, nv_);
    for (int i = 0; i < 6; ++i) d->qvel[i] = v0[i];
    for (int i = 0; i < na_; ++i) d->qvel[6 + i] = theta_dot_a[i];
    mj_step(m, d);
  }

  double time() const { return data_->time; }
  double ee_x() const { return data_->site_xpos[3 * ee_]; }
  // The largest |p_NE - p_d(t)| [m] measured since Reset: that the anchor tracks the path as
  // dasr's loop does (dasr scenario S1 prints dasr's max_position_error_m).
  double max_position_error() const { return max_position_error_; }
  // The dynamic state (time, qpos, qvel), to come back to a point of the path without replaying it.
  struct Snapshot {
    double time = 0.0;
    std::vector<mjtNum> qpos, qvel;
  };
  Snapshot Save() const {
    return {data_->time, std::vector<mjtNum>(data_->qpos, data_->qpos + model_->nq),
            std::vector<mjtNum>(data_->qvel, data_->qvel + model_->nv)};
  }
  void Restore(const Snapshot& s) {
    data_->time = s.time;
    mju_copy(data_->qpos, s.qpos.data(), model_->nq);
    mju_copy(data_->qvel, s.qvel.data(), model_->nv);
  }

 private:
  const dasr::Scenario& s1_;
  std::unique_ptr<mjModel, void (*)(mjModel*)> model_{nullptr, mj_deleteModel};
  std::unique_ptr<mjData, void (*)(mjData*)> data_{nullptr, mj_deleteData};
  int nv_ = 0, na_ = 0, ee_ = -1;
  RowMajor3Xd jacp_, jacr_;
  RowMajorXd M_;
  std::vector<mjtNum> qpos0_;
  std::unique_ptr<dasr::LineSlerpPath> path_;
  double max_position_error_ = 0.0;
};

// Per control step, from 1 s on S1's path as BM_S1ControlStepFarFromSingular times dasr (the SVD
// runs at every step here, so the anchor's cost does not depend on where on the path it is), in
// stretches of 200 steps like dasr's.
void BM_MujocoPlannerLoopStep(benchmark::State& bench) {
  const dasr::Scenario s1 = dasr::LoadScenario("S1");
  MujocoPlannerLoop loop(s1);
  while (loop.time() < 1.0) loop.Step();
  const MujocoPlannerLoop::Snapshot start = loop.Save();
  std::int64_t steps = 0;
  for (auto _ : bench) {
    loop.Step();
    if (++steps % 200 == 0) {
      bench.PauseTiming();
      loop.Restore(start);
      bench.ResumeTiming();
    }
  }
  benchmark::DoNotOptimize(loop.ee_x());
}
BENCHMARK(BM_MujocoPlannerLoopStep)->Unit(benchmark::kMicrosecond);

// S1's whole horizon (20 s at 1 kHz: 20000 steps), beside BM_S1WholeRun.
void BM_MujocoPlannerLoopWholeRun(benchmark::State& bench) {
  const dasr::Scenario s1 = dasr::LoadScenario("S1");
  MujocoPlannerLoop loop(s1);
  const auto steps = static_cast<std::int64_t>(s1.horizon / s1.control_period + 0.5);
  for (auto _ : bench) {
    loop.Reset();
    for (std::int64_t k = 0; k < steps; ++k) loop.Step();
    benchmark::DoNotOptimize(loop.ee_x());
  }
  bench.counters["max_position_error_mm"] = 1e3 * loop.max_position_error();
}
BENCHMARK(BM_MujocoPlannerLoopWholeRun)->Unit(benchmark::kMillisecond);

}  // namespace
