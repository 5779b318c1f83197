// Dispersions against the distributions they claim: moments, bounds, validity, determinism.
#include "campaign/dispersion.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>

namespace dasr {
namespace {

constexpr int kDraws = 4000;

Dispersion Scalar(Dispersion::Kind kind) {
  Dispersion d;
  d.name = d.parameter = "robot.base.mass_kg";
  d.kind = kind;
  return d;
}

TEST(Dispersion, NormalHasItsMeanAndDeviation) {
  Dispersion d = Scalar(Dispersion::Kind::kNormal);
  d.mode = Dispersion::Mode::kOffset;
  d.mean = 1.0;
  d.sigma = 0.5;
  double sum = 0, sum2 = 0;
  for (int i = 0; i < kDraws; ++i) {
    const double x = d.Sample(3, i, Eigen::VectorXd::Zero(1))[0];
    sum += x;
    sum2 += x * x;
  }
  const double mean = sum / kDraws, sd = std::sqrt(sum2 / kDraws - mean * mean);
  EXPECT_NEAR(mean, 1.0, 4 * 0.5 / std::sqrt(kDraws));
  EXPECT_NEAR(sd, 0.5, 0.05);
}

TEST(Dispersion, TruncatedNormalStaysInsideWithoutPilingUpAtTheBounds) {
  Dispersion d = Scalar(Dispersion::Kind::kTruncatedNormal);
  d.mode = Dispersion::Mode::kOffset;
  d.sigma = 1.0;
  d.low = -0.5;
  d.high = 1.5;
  int at_bound = 0;
  double min = 1e9, max = -1e9;
  for (int i = 0; i < kDraws; ++i) {
    const double x = d.Sample(4, i, Eigen::VectorXd::Zero(1))[0];
    min = std::min(min, x);
    max = std::max(max, x);
    if (x == d.low || x == d.high) ++at_bound;
  }
  EXPECT_GE(min, d.low);
  EXPECT_LE(max, d.high);
  EXPECT_EQ(at_bound, 0);  // by inverse CDF: clamping would put mass exactly on the bounds
  EXPECT_LT(min, d.low + 0.01);
  EXPECT_GT(max, d.high - 0.05);
}

TEST(Dispersion, UniformDirectionsCoverTheSphere) {
  Dispersion d;
  d.name = "dir";
  d.kind = Dispersion::Kind::kDirection;
  d.cone = M_PI;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (int i = 0; i < kDraws; ++i) {
    const Eigen::VectorXd v = d.Sample(5, i, Eigen::Vector3d(0, 0, 2.0));
    EXPECT_NEAR(v.norm(), 2.0, 1e-12);  // magnitude kept
    mean += v / 2.0;
  }
  EXPECT_LT((mean / kDraws).norm(), 4.0 / std::sqrt(kDraws));
}

TEST(Dispersion, UniformRotationsHaveZeroMeanTrace) {
  // For the Haar measure on SO(3), E[trace R] = 0 and E[trace R^2]... we check the first moment.
  Dispersion d;
  d.name = "rot";
  d.kind = Dispersion::Kind::kRotation;
  d.max_angle = M_PI;
  double trace = 0;
  const Eigen::Vector3d x(1, 0, 0);
  for (int i = 0; i < kDraws; ++i) {
    const Eigen::Vector3d y = d.Sample(6, i, x);
    trace += y.dot(x);  // = R(0,0); E = 0
  }
  EXPECT_NEAR(trace / kDraws, 0.0, 4 * std::sqrt(1.0 / 3.0) / std::sqrt(kDraws));
}

TEST(Dispersion, InertiaSamplesArePhysical) {
  Dispersion d;
  d.name = "inertia";
  d.kind = Dispersion::Kind::kInertia;
  d.moments_sigma = 0.3;
  d.rotation_sigma = 0.2;
  Eigen::Matrix3d I;
  I << 0.0926, 0, 0.1315, 0, 0.9053, 0, 0.1315, 0, 0.8451;  // B2a
  for (int i = 0; i < 1000; ++i) {
    const Eigen::VectorXd flat = d.Sample(7, i, Eigen::Map<const Eigen::VectorXd>(I.data(), 9));
    const Eigen::Matrix3d J = Eigen::Map<const Eigen::Matrix3d>(flat.data());
    EXPECT_LT((J - J.transpose()).norm(), 1e-15);
    const Eigen::Vector3d l = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(J).eigenvalues();
    ASSERT_GT(l[0], 0.0) << i;
    ASSERT_GE(l[0] + l[1], l[2] * (1 - 1e-12)) << i;
  }
}

TEST(Dispersion, DrawsArePureFunctionsOfSeedTrialAndName) {
  Dispersion a = Scalar(Dispersion::Kind::kNormal);
  a.sigma = 0.1;
  Dispersion b = a;
  b.name = "another";
  const Eigen::VectorXd nominal = Eigen::VectorXd::Constant(1, 400.0);
  EXPECT_EQ(a.Sample(1, 17, nominal), a.Sample(1, 17, nominal));
  EXPECT_NE(a.Sample(1, 17, nominal), a.Sample(1, 18, nominal));
  EXPECT_NE(a.Sample(1, 17, nominal), a.Sample(2, 17, nominal));
  EXPECT_NE(a.Sample(1, 17, nominal), b.Sample(1, 17, nominal));
}

}  // namespace
}  // namespace dasr
