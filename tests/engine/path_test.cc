// The desired path against its own definition: endpoints, and velocities by differencing.
#include "path/line_slerp_path.h"

#include <gtest/gtest.h>

#include "math/so3.h"

namespace dasr {
namespace {

TEST(LineSlerpPath, StartsAndEndsWhereAskedAndIsHeldAfter) {
  const Eigen::Vector3d p0(0.1, 0.2, 0.3), p1(-0.4, 0.5, 0.9);
  const Eigen::Quaterniond q0(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()));
  const Eigen::Quaterniond q1(Eigen::AngleAxisd(-1.2, Eigen::Vector3d(-1, 0, 2).normalized()));
  const LineSlerpPath path(p0, q0, p1, q1, 10.0);
  EXPECT_LT((path.At(0.0).p_NX - p0).norm(), 1e-15);
  EXPECT_LT(path.At(0.0).q_NX.angularDistance(q0), 1e-12);
  EXPECT_LT((path.At(10.0).p_NX - p1).norm(), 1e-15);
  EXPECT_LT(path.At(10.0).q_NX.angularDistance(q1), 1e-12);
  EXPECT_LT(path.At(15.0).q_NX.angularDistance(q1), 1e-12);
  EXPECT_EQ(path.At(15.0).v_NX, Eigen::Vector3d::Zero());
  EXPECT_EQ(path.At(15.0).w_NX, Eigen::Vector3d::Zero());
  EXPECT_LT(path.At(0.0).v_NX.norm(), 1e-15);  // the quintic starts and ends at rest
}

TEST(LineSlerpPath, VelocitiesAreTheExactTimeDerivatives) {
  const Eigen::Quaterniond q0(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()));
  const Eigen::Quaterniond q1(Eigen::AngleAxisd(2.5, Eigen::Vector3d(-1, 0, 2).normalized()));
  const LineSlerpPath path(Eigen::Vector3d::Zero(), q0, Eigen::Vector3d(1, -1, 2), q1, 10.0);
  const double h = 1e-5;
  for (double t : {0.5, 2.0, 5.0, 7.7, 9.9}) {
    const PoseAndTwist a = path.At(t - h), b = path.At(t + h), c = path.At(t);
    EXPECT_LT(((b.p_NX - a.p_NX) / (2 * h) - c.v_NX).norm(), 1e-8);
    const Eigen::Vector3d w = Vee((b.q_NX.toRotationMatrix() - a.q_NX.toRotationMatrix()) / (2 * h) *
                                  c.q_NX.toRotationMatrix().transpose());
    EXPECT_LT((w - c.w_NX).norm(), 1e-8) << "t = " << t;
  }
}

TEST(LineSlerpPath, TakesTheShortWay) {
  const Eigen::Quaterniond q0 = Eigen::Quaterniond::Identity();
  Eigen::Quaterniond q1(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()));
  q1.coeffs() = -q1.coeffs();  // the same attitude, written with w < 0
  const LineSlerpPath path(Eigen::Vector3d::Zero(), q0, Eigen::Vector3d::Zero(), q1, 1.0);
  EXPECT_NEAR(path.At(0.5).q_NX.angularDistance(q0), 0.2, 1e-12);
}

}  // namespace
}  // namespace dasr
