// The per-state computation allocates nothing once its workspace exists: every global operator new
// in this executable is counted.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include "planner/planner.h"
#include "plant/kinematic_plant.h"
#include "robot/kinematics.h"
#include "robot/momentum.h"
#include "robot/robot_file.h"

namespace {
std::atomic<long> g_allocations{0};
}

// GCC 12 warns that free() meets memory from operator new; here both are ours and use malloc.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace dasr {
namespace {

TEST(Allocation, CountingWorks) {
  const long before = g_allocations.load();
  std::vector<double> v(100, 1.0);  // a real allocation that the compiler may not elide
  const long after = g_allocations.load();
  EXPECT_EQ(v.size(), 100u);
  EXPECT_EQ(after - before, 1);
}

TEST(Allocation, KinematicsMomentumAndBaseVelocityAllocateNothing) {
  const Robot robot = DefaultRobot();
  RobotState state = RobotState::Initial(robot);
  Kinematics kin(robot);
  RobotVelocity velocity = RobotVelocity::Zero(robot);
  velocity.theta_dot_a.setConstant(0.2);
  velocity.theta_dot_b.setConstant(-0.1);
  velocity.wheel_speeds.setConstant(0.3);
  Vector6d sink = Vector6d::Zero();
  const long before = g_allocations.load();
  for (int i = 0; i < 100; ++i) {
    state.theta_a[1] += 1e-3;
    ComputeKinematics(robot, state, &kin);
    const Vector6d F = MomentumBodyByBody(robot, kin, velocity);
    sink += BaseVelocity(kin, F, velocity) + MomentumFromMap(kin, velocity);
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
  EXPECT_TRUE(sink.allFinite());
}

TEST(Allocation, AControlStepPlanAndPlantAllocatesNothing) {
  const Robot robot = DefaultRobot();
  const RobotState initial = RobotState::Initial(robot);
  // The shipped planner as the scenario runner calls it: through the Controller interface.
  const std::unique_ptr<Controller> controller = MakeController(robot, PlannerOptions{});
  PlannerCommand cmd;
  cmd.theta_dot_a = Eigen::VectorXd::Zero(robot.num_joints(ArmId::kMission));
  cmd.theta_dot_b = Eigen::VectorXd::Zero(robot.num_joints(ArmId::kBalance));
  cmd.wheel_speeds = Eigen::VectorXd::Zero(robot.num_wheels());
  PlantOptions options;
  options.disturbances.push_back(Disturbance{0.01, 0.02, Eigen::Vector3d(0.5, 0, 0), Eigen::Vector3d(0, 0, 0.1)});
  KinematicPlant plant(robot, options, initial, Vector6d::Zero());
  PlantMeasurement measured;
  plant.Measure(&measured);  // sizes the measurement's vectors once
  PlannerInput input;
  Kinematics kin(robot);
  ComputeKinematics(robot, initial, &kin);
  input.desired_ee.p_NX = kin.p_NE + Eigen::Vector3d(1e-3, 0, 0);
  input.desired_ee.q_NX = Eigen::Quaterniond(kin.R_NE);
  input.desired_base.p_NX = initial.p_NC0;
  const long before = g_allocations.load();
  for (int k = 0; k < 50; ++k) {
    plant.Measure(&measured);
    input.robot = &robot;
    input.measured = &measured.state;
    input.kinematics = &plant.kinematics();
    input.p_NE = measured.p_NE;
    input.q_NE = measured.q_NE;
    input.F = plant.momentum();
    controller->Plan(input, &cmd);
    plant.Step(cmd.theta_dot_a, cmd.theta_dot_b, cmd.wheel_speeds, 1e-3);
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
  EXPECT_TRUE(plant.state().p_NC0.allFinite());
}

TEST(Allocation, TheDampedInverseNearASingularityAllocatesNothing) {
  // Near the wrist singularity the one-sided Jacobi route runs instead of the Gauss-Jordan shortcut:
  // cold, then warm-started from a state as the planner does.
  const Robot robot = DefaultRobot();
  RobotState state = RobotState::Initial(robot);
  state.theta_a[4] = 1e-3;
  Kinematics kin(robot);
  ComputeKinematics(robot, state, &kin);
  const SmallMatrix Jm = kin.Jm;
  const SmallVector x = SmallVector::Constant(6, 0.1);
  SmallVector y;
  const long before = g_allocations.load();
  const DampedInverseInfo info = ApplyDampedInverse(Jm, x, DampingOptions{}, &y);
  DampedInverseState warm;
  for (int k = 0; k < 3; ++k) ApplyDampedInverse(Jm, x, DampingOptions{}, &y, &warm);
  EXPECT_EQ(g_allocations.load() - before, 0);
  EXPECT_EQ(warm.size, 6);
  EXPECT_TRUE(info.sigma_min_exact);
  EXPECT_TRUE(info.damped);
}

}  // namespace
}  // namespace dasr
