// rapidcheck properties of the paper's claims and of the physics, over generated robots, states,
// gains and pulses (properties/generators.h). Counts: RC_PARAMS="max_success=1000" raises them; a
// failure prints the shrunk counterexample and the RC_PARAMS="reproduce=..." line that replays it.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <Eigen/LU>
#include <Eigen/SVD>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <thread>

#include "campaign/campaign.h"
#include "campaign/trial.h"
#include "math/damped_inverse.h"
#include "math/mrp.h"
#include "plant/kinematic_plant.h"
#include "properties/closed_loop.h"
#include "properties/generators.h"
#include "robot/kinematics.h"
#include "robot/momentum.h"

namespace dasr {
namespace {

using properties::InRange;

#ifdef DASR_SANITIZED
// Under the sanitizers a closed-loop case runs about 30 times slower, and what they check (memory
// errors, undefined behaviour, races) is in the code each case runs, not in the number of cases: 25
// cases per property, unless RC_PARAMS says otherwise. rapidcheck reads RC_PARAMS at the first property.
[[maybe_unused]] const int kSanitizedCases = setenv("RC_PARAMS", "max_success=25", /*overwrite=*/0);
#endif

constexpr double kEps = 0.02;      // relative slack of the decay bound (second-order effects of holding)
constexpr double kDelta = 1e-10;   // absolute floor: zero on a path at rest, up to round-off

Eigen::Vector3d Vec(double max) { return Eigen::Vector3d(*InRange(-max, max), *InRange(-max, max), *InRange(-max, max)); }

properties::ClosedLoopCase GenCase(bool ee_offset, bool base_offset) {
  properties::ClosedLoopCase c;
  c.robot = *properties::GenRobotParams();
  c.state = *properties::GenState(c.robot, false);
  c.planner.k_e = *properties::GenGains();
  c.planner.k_0 = *properties::GenGains();
  if (ee_offset) {
    c.ee_position_offset = Vec(0.01);
    c.ee_rotation_offset = Vec(0.05);
  }
  if (base_offset) {
    c.base_position_offset = Vec(0.001);
    c.base_rotation_offset = Vec(0.01);
  }
  return c;
}

// eqs. (19), (24): outside the singular region, with exact model and momentum, both errors decay at
// least at their smallest gain (ZOH realises -ln(1 - k h)/h > k).
RC_GTEST_PROP(ClosedLoop, EndEffectorAndBaseErrorsDecayAtTheirGains, ()) {
  const properties::ClosedLoopCase c = GenCase(true, true);
  const properties::ClosedLoopTrace trace = properties::RunClosedLoop(c);
  RC_PRE(trace.min_sigma_Jm > c.planner.xi && trace.min_sigma_JTwb > c.planner.xi);
  RC_CLASSIFY(trace.min_sigma_Jm < 0.1, "J_m within 2 xi of singular");
  RC_CLASSIFY(c.planner.k_e.minCoeff() < 1.0, "slow k_e");
  RC_CLASSIFY(c.planner.k_e.maxCoeff() > 3.5, "fast k_e");
  std::string why;
  const bool ee = properties::DecaysAtLeastAt(trace.t, trace.ee_error, c.planner.k_e.minCoeff(), kEps, kDelta, &why);
  if (!ee) RC_LOG() << "end effector: " << why << "\n";
  RC_ASSERT(ee);
  const bool base = properties::DecaysAtLeastAt(trace.t, trace.base_error, c.planner.k_0.minCoeff(), kEps, kDelta, &why);
  if (!base) RC_LOG() << "base: " << why << "\n";
  RC_ASSERT(base);
}

// On a moving path the bound gains the floor delta(h) that holding the rates over a period sets.
RC_GTEST_PROP(ClosedLoop, OnAMovingPathTheErrorDecaysToTheHoldingFloor, ()) {
  properties::ClosedLoopCase c = GenCase(true, false);
  c.path_position_offset = Vec(0.03);
  c.path_rotation_offset = Vec(0.1);
  c.path_duration = *InRange(0.5, 2.0);
  c.duration = c.path_duration;
  const properties::ClosedLoopTrace trace = properties::RunClosedLoop(c);
  RC_PRE(trace.min_sigma_Jm > c.planner.xi && trace.min_sigma_JTwb > c.planner.xi);
  const double delta = properties::HoldingFloor(c, trace);
  RC_CLASSIFY(delta > 1e-4, "fast path");
  std::string why;
  const bool ok = properties::DecaysAtLeastAt(trace.t, trace.ee_error, c.planner.k_e.minCoeff(), kEps, delta + kDelta, &why);
  if (!ok) RC_LOG() << why << " (delta(h) = " << delta << ")\n";
  RC_ASSERT(ok);
}

// Base stabilisation: with the end effector on target and the balance arm and wheels away from
// their singular sets, the base pose error decays at k_0.
RC_GTEST_PROP(ClosedLoop, BasePoseErrorDecaysAtK0, ()) {
  const properties::ClosedLoopCase c = GenCase(false, true);
  const properties::ClosedLoopTrace trace = properties::RunClosedLoop(c);
  RC_PRE(trace.min_sigma_Jm > c.planner.xi && trace.min_sigma_JTwb > c.planner.xi);
  RC_CLASSIFY(trace.min_sigma_JTwb < 1.0, "J_Tw^b below 1 kg m");
  std::string why;
  const bool decays = properties::DecaysAtLeastAt(trace.t, trace.base_error, c.planner.k_0.minCoeff(), kEps, kDelta, &why);
  if (!decays) RC_LOG() << why << "\n";
  RC_ASSERT(decays);
  RC_ASSERT(trace.base_error.front() > 1e-5);  // there was an error to remove
}

// The momentum summed body by body (not through H) stays at its initial value between disturbances
// and jumps by exactly the applied impulse across a pulse.
RC_GTEST_PROP(Momentum, BodyByBodyIsConservedAndJumpsByTheImpulse, ()) {
  const Robot robot(*properties::GenRobotParams());
  const RobotState state = *properties::GenState(robot.params(), *rc::gen::arbitrary<bool>());
  Vector6d F0;
  F0 << Vec(0.5), Vec(0.5);
  PlantOptions options;
  Disturbance d{*InRange(0.02, 0.05), *InRange(0.005, 0.02), Vec(1.0), Vec(1.0)};
  options.disturbances.push_back(d);
  RC_CLASSIFY(d.linear_impulse.norm() > 1.0, "large linear impulse");
  KinematicPlant plant(robot, options, state, F0);
  const Eigen::VectorXd ra = Eigen::VectorXd::NullaryExpr(robot.num_joints(ArmId::kMission), [] { return *InRange(-0.5, 0.5); });
  const Eigen::VectorXd rb = Eigen::VectorXd::NullaryExpr(robot.num_joints(ArmId::kBalance), [] { return *InRange(-0.5, 0.5); });
  const Eigen::VectorXd rw = Eigen::VectorXd::NullaryExpr(robot.num_wheels(), [] { return *InRange(-1.0, 1.0); });
  for (int n = 0; n < 100; ++n) {
    plant.Step(ra, rb, rw, 1e-3);
    Kinematics kin(robot);  // a sweep of its own at the plant's state
    ComputeKinematics(robot, plant.state(), &kin);
    double largest = 0.0;
    const Vector6d bodies = MomentumBodyByBody(robot, kin, plant.velocity(), &largest);
    const double scale = std::max({largest, F0.norm(), 1.0});
    const double t = plant.time();
    if (t < d.start - 1e-12) {
      RC_ASSERT((bodies - F0).norm() <= 1e-12 * scale);
    } else if (t > d.start + d.duration + 1e-12) {
      RC_ASSERT((bodies.head<3>() - (F0.head<3>() + d.linear_impulse)).norm() <= 1e-12 * scale);
      RC_ASSERT((plant.momentum().head<3>() - (F0.head<3>() + d.linear_impulse)).norm() <= 1e-14 * scale);
    }
    RC_ASSERT((bodies - plant.momentum()).norm() <= 1e-12 * scale);
    RC_ASSERT(plant.MomentumResidual() <= 1e-12 * scale);  // the plant's own check, summed in B
  }
}

// The system centre of mass moves at P / M.
RC_GTEST_PROP(Momentum, SystemCentreOfMassMovesAtPOverM, ()) {
  const Robot robot(*properties::GenRobotParams());
  const RobotState state = *properties::GenState(robot.params(), false);
  Vector6d F0;
  F0 << Vec(2.0), Vec(1.0);
  KinematicPlant plant(robot, PlantOptions{}, state, F0);
  const Eigen::Vector3d c0 = plant.kinematics().p_NScm;
  const Eigen::VectorXd ra = Eigen::VectorXd::NullaryExpr(robot.num_joints(ArmId::kMission), [] { return *InRange(-0.5, 0.5); });
  const Eigen::VectorXd rb = Eigen::VectorXd::NullaryExpr(robot.num_joints(ArmId::kBalance), [] { return *InRange(-0.5, 0.5); });
  const Eigen::VectorXd rw = Eigen::VectorXd::NullaryExpr(robot.num_wheels(), [] { return *InRange(-1.0, 1.0); });
  for (int n = 0; n < 50; ++n) plant.Step(ra, rb, rw, 1e-3);
  const Eigen::Vector3d expected = F0.head<3>() / robot.total_mass() * plant.time();
  RC_ASSERT((plant.kinematics().p_NScm - c0 - expected).norm() <= 1e-9 * expected.norm() + 1e-13);
}

// MRP: the shadow-set switch keeps |sigma| <= 1 and the attitude; G^-1 = G^T / (1 + |s|^2)^2;
// 4 atan |sigma| is the quaternion's angle.
RC_GTEST_PROP(Mrp, ShadowSetIdentitiesAndAngle, ()) {
  Eigen::Quaterniond q(*InRange(-1, 1), *InRange(-1, 1), *InRange(-1, 1), *InRange(-1, 1));
  RC_PRE(q.norm() > 0.1);
  q.normalize();
  RC_CLASSIFY(q.w() < 0, "w < 0: the switch acts");
  const Eigen::Vector3d s = MrpFromQuaternion(q);
  RC_ASSERT(s.norm() <= 1.0 + 1e-15);
  const double n2 = s.squaredNorm();
  const Eigen::Quaterniond back((1 - n2) / (1 + n2), 2 * s.x() / (1 + n2), 2 * s.y() / (1 + n2), 2 * s.z() / (1 + n2));
  RC_ASSERT((back.toRotationMatrix() - q.toRotationMatrix()).norm() < 1e-12);
  RC_ASSERT((MrpG(s).inverse() - MrpGInverse(s)).norm() < 1e-12 * MrpGInverse(s).norm());
  const double angle = 2 * std::acos(std::min(1.0, std::abs(q.w())));
  RC_ASSERT(std::abs(MrpAngle(s) - angle) < 1e-7);
}

using Matrix6 = Eigen::Matrix<double, 6, 6>;

Matrix6 GenOrthogonal() {
  Matrix6 a;
  for (int i = 0; i < 36; ++i) a(i) = *InRange(-1, 1);
  return Eigen::HouseholderQR<Matrix6>(a).householderQ();
}

// eq. (22) with ERRATA E3: the exact inverse when every sigma_i > xi (by LU or by SVD), continuous
// in sigma at xi, and |y| <= |x| max_i sigma_i / (sigma_i^2 + lambda_i^2).
RC_GTEST_PROP(DampedInverse, ExactAboveXiContinuousAtXiAndBounded, ()) {
  const DampingOptions paper;
  // Regimes: 0 every sigma above xi; 1 above, two just above xi (the LU bound fails: the SVD runs);
  // 2 anything, some below xi (damped).
  const int regime = *rc::gen::element(0, 1, 2);
  RC_TAG(regime == 0 ? "well conditioned" : regime == 1 ? "just above xi" : "some below xi");
  const bool all_above = regime != 2;
  Eigen::Matrix<double, 6, 1> s;
  for (int i = 0; i < 6; ++i) s[i] = all_above ? *InRange(paper.xi * 1.01, 3.0) : *InRange(0.0, 3.0);
  if (regime == 1) s[4] = *InRange(paper.xi * 1.01, paper.xi * 1.3), s[5] = *InRange(paper.xi * 1.01, paper.xi * 1.3);
  if (regime == 2) s[5] = *InRange(0.0, paper.xi);
  std::sort(s.data(), s.data() + 6, std::greater<>());
  const Matrix6 U = GenOrthogonal(), V = GenOrthogonal();
  const SmallMatrix A = U * s.asDiagonal() * V.transpose();
  SmallVector x(6);
  for (int i = 0; i < 6; ++i) x[i] = *InRange(-1, 1);
  SmallVector y;
  const DampedInverseInfo info = ApplyDampedInverse(A, x, paper, &y);
  RC_CLASSIFY(info.sigma_min_exact, "SVD path");
  RC_CLASSIFY(info.damped, "damped");
  if (all_above) {
    const SmallVector exact = Eigen::Matrix<double, 6, 6>(A).fullPivLu().solve(Eigen::Matrix<double, 6, 1>(x));
    RC_ASSERT((y - exact).norm() <= 1e-9 * exact.norm());
  }
  double bound = 0.0;
  for (int i = 0; i < 6; ++i) bound = std::max(bound, s[i] / (s[i] * s[i] + DampingSquared(s[i], i == 5, paper)));
  RC_ASSERT(y.norm() <= x.norm() * bound * (1 + 1e-9) + 1e-12);
  // Continuity at xi: the smallest singular value just below and just above.
  Eigen::Matrix<double, 6, 1> lo = s, hi = s;
  lo[5] = paper.xi * (1 - 1e-9);
  hi[5] = paper.xi * (1 + 1e-9);
  SmallVector y_lo, y_hi;
  ApplyDampedInverse(SmallMatrix(U * lo.asDiagonal() * V.transpose()), x, paper, &y_lo);
  ApplyDampedInverse(SmallMatrix(U * hi.asDiagonal() * V.transpose()), x, paper, &y_hi);
  RC_ASSERT((y_lo - y_hi).norm() <= 1e-6 * x.norm() / paper.xi);
}

// A trial's result does not depend on the thread it runs on or on what ran before it.
RC_GTEST_PROP(Determinism, ATrialIsTheSameOnAnyThreadInAnyOrder, ()) {
  static const Campaign campaign = LoadCampaign(std::string(DASR_SOURCE_DIR) + "/tests/data/campaigns/small.toml");
  const std::int64_t i = *rc::gen::inRange<std::int64_t>(0, campaign.trials);
  const std::int64_t other = *rc::gen::inRange<std::int64_t>(0, campaign.trials);
  const TrialRecord first = RunTrial(campaign, i, false);
  TrialRecord elsewhere;
  std::thread([&] {
    RunTrial(campaign, other, false);  // something else first, on another thread
    elsewhere = RunTrial(campaign, i, false);
  }).join();
  RC_ASSERT(first.inputs_json == elsewhere.inputs_json);
  RC_ASSERT(first.outcome == elsewhere.outcome);
  RC_ASSERT(std::memcmp(&first.metrics.max_position_error_m, &elsewhere.metrics.max_position_error_m, sizeof(double)) == 0);
  RC_ASSERT(std::memcmp(&first.metrics.max_base_position_error_m, &elsewhere.metrics.max_base_position_error_m, sizeof(double)) == 0);
  RC_ASSERT(first.metrics.steps == elsewhere.metrics.steps);
}

}  // namespace
}  // namespace dasr
