// MRP error, shadow set and G(sigma) against quaternion algebra and finite differences.
#include "math/mrp.h"

#include <gtest/gtest.h>

#include <random>

#include "math/so3.h"

namespace dasr {
namespace {

Eigen::Quaterniond RandomQuaternion(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized();
}

TEST(Mrp, ShadowSetLeavesTheAttitudeAndKeepsTheNormAtMostOne) {
  std::mt19937_64 rng(1);
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Quaterniond q = RandomQuaternion(rng);
    Eigen::Quaterniond minus_q;
    minus_q.coeffs() = -q.coeffs();
    const Eigen::Vector3d s = MrpFromQuaternion(q);
    EXPECT_LE(s.norm(), 1.0 + 1e-15);
    EXPECT_LT((MrpFromQuaternion(minus_q) - s).norm(), 1e-14);  // q and -q: one attitude, one sigma
    // The unswitched MRP of the quaternion with w < 0 is the shadow of s (eq. 11).
    const Eigen::Quaterniond neg = q.w() < 0 ? q : minus_q;
    const Eigen::Vector3d raw = neg.vec() / (1.0 + neg.w());
    EXPECT_LT((-raw / raw.squaredNorm() - s).norm(), 1e-9 * std::max(1.0, raw.norm()));
  }
}

TEST(Mrp, ErrorAngleEqualsTheQuaternionAngle) {
  std::mt19937_64 rng(2);
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Quaterniond qd = RandomQuaternion(rng), q = RandomQuaternion(rng);
    const double angle = Eigen::AngleAxisd(qd.conjugate() * q).angle();  // in [0, pi] after taking the short way
    EXPECT_NEAR(MrpAngle(MrpError(qd, q)), std::min(angle, 2 * M_PI - angle), 1e-12);
  }
}

TEST(Mrp, GInverseIsGTransposeOverOnePlusNormSquaredSquared) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Vector3d s(u(rng), u(rng), u(rng));
    EXPECT_LT((MrpG(s).inverse() - MrpGInverse(s)).norm(), 1e-12 * MrpGInverse(s).norm());
    EXPECT_LT((MrpG(s) * s - (1 + s.squaredNorm()) * s).norm(), 1e-14);  // G sigma = (1 + |sigma|^2) sigma (E5)
  }
}

TEST(Mrp, KinematicsHoldWithAngularVelocityInTheMovingFrame) {
  // ERRATA E5: sigma_dot = 1/4 G(sigma) w_NE_E, the angular velocity in the moving frame; check by differencing.
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double h = 1e-6;
  for (int i = 0; i < 100; ++i) {
    const Eigen::Quaterniond qd = RandomQuaternion(rng);
    const Eigen::Quaterniond q = qd * Eigen::Quaterniond(Eigen::AngleAxisd(2.0 * u(rng), Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized()));
    const Eigen::Vector3d w_NE(u(rng), u(rng), u(rng));  // angular velocity of E in N, expressed in N
    auto turned = [&](double t) { return Eigen::Quaterniond(Eigen::AngleAxisd(t * w_NE.norm(), w_NE.normalized())) * q; };
    const Eigen::Vector3d sigma_dot = (MrpError(qd, turned(h)) - MrpError(qd, turned(-h))) / (2 * h);
    const Eigen::Vector3d sigma = MrpError(qd, q);
    const Eigen::Vector3d expected = 0.25 * MrpG(sigma) * (q.toRotationMatrix().transpose() * w_NE);
    EXPECT_LT((sigma_dot - expected).norm(), 1e-7 * expected.norm());
  }
}

}  // namespace
}  // namespace dasr
