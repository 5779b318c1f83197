// The path generator's singular sets against closed forms for the paper's arm.
#include "path/singular_crossing.h"

#include <gtest/gtest.h>

#include <numbers>

#include "math/damped_inverse.h"
#include "robot/kinematics.h"
#include "robot/robot_file.h"

namespace dasr {
namespace {

TEST(SingularCrossing, WristSetIsTheta5EqualsZero) {
  const Robot robot = DefaultRobot();
  const RobotState s = RobotState::Initial(robot);  // theta5 = -0.756
  EXPECT_NEAR(SingularKeyJointValue(robot, s, SingularFamily::kWrist), 0.0, 1e-7);
  RobotState at = s;
  at.theta_a[4] = 0.0;
  EXPECT_LT(SingularMeasure(robot, at, SingularFamily::kWrist), 1e-12);
  Kinematics kin(robot);
  ComputeKinematics(robot, at, &kin);
  EXPECT_LT(SingularValues(SmallMatrix(kin.Jm)).minCoeff(), 1e-12);  // J_m itself loses rank there
}

TEST(SingularCrossing, ElbowSetIsWhereLinksTwoAndThreeLineUp) {
  // Links 2 and 3 turn about parallel y axes; their x-z projections are (0.3, 0.3) and
  // (0.3 cos q3, -0.3 sin q3): collinear at q3 = -pi/4 (the nearest to theta3_0 = 0.161).
  const Robot robot = DefaultRobot();
  const RobotState s = RobotState::Initial(robot);
  const double q3 = SingularKeyJointValue(robot, s, SingularFamily::kElbow);
  EXPECT_NEAR(q3, -std::numbers::pi / 4, 1e-6);
  RobotState at = s;
  at.theta_a[2] = q3;
  Kinematics kin(robot);
  ComputeKinematics(robot, at, &kin);
  EXPECT_LT(SingularValues(SmallMatrix(kin.Jm)).minCoeff(), 1e-6);
}

TEST(SingularCrossing, ShoulderSetIsAClosestApproachOfTheWristCentreToJointOnesAxis) {
  const Robot robot = DefaultRobot();
  const RobotState s = RobotState::Initial(robot);
  const double q2 = SingularKeyJointValue(robot, s, SingularFamily::kShoulder);
  ASSERT_TRUE(std::isfinite(q2));
  RobotState at = s, before = s, after = s;
  at.theta_a[1] = q2;
  before.theta_a[1] = q2 - 0.01;
  after.theta_a[1] = q2 + 0.01;
  const double m = SingularMeasure(robot, at, SingularFamily::kShoulder);
  EXPECT_LT(m, SingularMeasure(robot, before, SingularFamily::kShoulder));
  EXPECT_LT(m, SingularMeasure(robot, after, SingularFamily::kShoulder));
}

TEST(SingularCrossing, GoalJointsPutTheKeyJointAtTheSetPlusTheOffset) {
  const Robot robot = DefaultRobot();
  const RobotState s = RobotState::Initial(robot);
  const Eigen::VectorXd goal = CrossingGoalJoints(robot, s, s.theta_a, SingularFamily::kWrist, 0.25);
  EXPECT_NEAR(goal[4], 0.25, 1e-7);
  EXPECT_EQ(goal.head<4>(), s.theta_a.head<4>());
  EXPECT_EQ(goal[5], s.theta_a[5]);
}

}  // namespace
}  // namespace dasr
