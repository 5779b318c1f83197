// Dispersions as maps from standard normals u to values, against the laws they claim (closed-form
// CDFs, Kolmogorov-Smirnov at the 1% level), their supports for every u, and their continuity.
#include "campaign/dispersion.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>

#include "common/counter_rng.h"

namespace dasr {
namespace {

constexpr int kDraws = 4000;
const double kKsBound = 1.63 / std::sqrt(kDraws);  // Kolmogorov-Smirnov, 1% level

// d standard normals for draw i, independent of the code under test (Box-Muller in CounterRng).
Eigen::VectorXd Normals(int d, int i) {
  const CounterRng rng(99, "dispersion_test", static_cast<std::uint64_t>(i));
  Eigen::VectorXd u(d);
  for (int k = 0; k < d; ++k) u[k] = rng.Normal(static_cast<std::uint64_t>(k));
  return u;
}

// Largest distance between the empirical CDF of `x` and `cdf`.
double KsDistance(std::vector<double> x, const std::function<double(double)>& cdf) {
  std::sort(x.begin(), x.end());
  double worst = 0.0;
  const double n = static_cast<double>(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double f = cdf(x[i]);
    worst = std::max({worst, std::abs(f - static_cast<double>(i) / n), std::abs(f - static_cast<double>(i + 1) / n)});
  }
  return worst;
}

Dispersion Scalar(Dispersion::Kind kind) {
  Dispersion d;
  d.name = d.parameter = "robot.base.mass_kg";
  d.kind = kind;
  d.mode = Dispersion::Mode::kOffset;
  return d;
}

double Draw(const Dispersion& d, double u) { return d.Map(&u, Eigen::VectorXd::Zero(1))[0]; }

TEST(Dispersion, ScalarLawsAreTheirQuantileFunctionsOfPhiU) {
  Dispersion normal = Scalar(Dispersion::Kind::kNormal);
  normal.mean = 1.0;
  normal.sigma = 0.5;
  EXPECT_EQ(Draw(normal, 0.7), 1.0 + 0.5 * 0.7);
  Dispersion uniform = Scalar(Dispersion::Kind::kUniform);
  uniform.low = 2.0;
  uniform.high = 6.0;
  EXPECT_DOUBLE_EQ(Draw(uniform, 0.0), 4.0);                       // Phi(0) = 1/2
  EXPECT_NEAR(Draw(uniform, 1.0), 2.0 + 4.0 * 0.8413447460685429, 1e-12);  // Phi(1), tabled
  Dispersion log_normal = Scalar(Dispersion::Kind::kLogNormal);
  log_normal.mode = Dispersion::Mode::kScale;
  log_normal.sigma = 0.3;
  EXPECT_DOUBLE_EQ(log_normal.Map(std::vector<double>{-1.5}.data(), Eigen::VectorXd::Constant(1, 2.0))[0], 2.0 * std::exp(-0.45));
  Dispersion choice = Scalar(Dispersion::Kind::kChoice);
  choice.choices = {10, 20, 30, 40};
  // Quartiles of the standard normal: -0.6745, 0, 0.6745.
  EXPECT_EQ(Draw(choice, -0.7), 10);
  EXPECT_EQ(Draw(choice, -0.6), 20);
  EXPECT_EQ(Draw(choice, 0.6), 30);
  EXPECT_EQ(Draw(choice, 0.7), 40);
  EXPECT_EQ(Draw(choice, -50), 10);
  EXPECT_EQ(Draw(choice, 50), 40);
}

TEST(Dispersion, TruncatedNormalFollowsItsCdfAndStaysInsideForEveryU) {
  Dispersion d = Scalar(Dispersion::Kind::kTruncatedNormal);
  d.sigma = 1.0;
  d.low = -0.5;
  d.high = 1.5;
  auto Phi = [](double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); };
  const double pa = Phi(d.low), pb = Phi(d.high);
  // The map is the quantile function at Phi(u): the truncated law's CDF at x(u) is Phi(u).
  for (double u = -6.0; u <= 6.0; u += 0.01) {
    const double x = Draw(d, u);
    EXPECT_NEAR((Phi(x) - pa) / (pb - pa), Phi(u), 1e-13) << u;
    EXPECT_GT(x, d.low) << u;  // no clamping mass at the bounds
    EXPECT_LT(x, d.high) << u;
  }
  for (const double u : {-40.0, -8.0, 8.0, 40.0}) {
    const double v = Draw(d, u);
    EXPECT_GE(v, d.low) << u;
    EXPECT_LE(v, d.high) << u;
  }
  // An interval far in the upper tail keeps its digits (worked by symmetry in the lower tail).
  d.low = 8.0;
  d.high = 9.0;
  EXPECT_GT(Draw(d, 0.0), 8.0);
  EXPECT_LT(Draw(d, 0.0), 8.2);
}

TEST(Dispersion, DirectionsAreUniformOverTheirCapAndKeepTheMagnitude) {
  for (const double cone : {std::numbers::pi, 0.4}) {
    Dispersion d;
    d.name = "dir";
    d.kind = Dispersion::Kind::kDirection;
    d.cone = cone;
    ASSERT_EQ(d.Dimension(), 3);
    const Eigen::Vector3d axis = Eigen::Vector3d(1, 2, -2).normalized() * 3.0;
    std::vector<double> cosines, azimuths;
    const Eigen::Quaterniond to_local = Eigen::Quaterniond::FromTwoVectors(axis, Eigen::Vector3d::UnitZ());
    for (int i = 0; i < kDraws; ++i) {
      const Eigen::VectorXd v = d.Map(Normals(3, i).data(), axis);
      ASSERT_NEAR(v.norm(), 3.0, 1e-12);
      const Eigen::Vector3d local = to_local * (Eigen::Vector3d(v) / 3.0);
      cosines.push_back(local.z());
      azimuths.push_back(std::atan2(local.y(), local.x()));
    }
    const double c0 = std::cos(cone);
    // Uniform on the cap: cos(theta) uniform on [cos cone, 1], azimuth uniform on (-pi, pi].
    EXPECT_LT(KsDistance(cosines, [&](double c) { return (c - c0) / (1.0 - c0); }), kKsBound) << cone;
    EXPECT_LT(KsDistance(azimuths, [](double a) { return (a + std::numbers::pi) / (2 * std::numbers::pi); }), kKsBound) << cone;
    EXPECT_GE(*std::min_element(cosines.begin(), cosines.end()), c0 - 1e-12);
  }
}

TEST(Dispersion, RotationsFollowHaarOrTheBallLaw) {
  Dispersion haar;
  haar.kind = Dispersion::Kind::kRotation;
  haar.max_angle = std::numbers::pi;
  ASSERT_EQ(haar.Dimension(), 4);
  Dispersion ball = haar;
  ball.max_angle = 0.5;
  ASSERT_EQ(ball.Dimension(), 3);
  // The turn angle of draw i: the rotation that takes the x and y axes where the map sends them.
  auto angle_of = [](const Dispersion& d, int i) {
    const Eigen::VectorXd u = Normals(d.Dimension(), i);
    const Eigen::Vector3d x = d.Map(u.data(), Eigen::Vector3d::UnitX());
    const Eigen::Vector3d y = d.Map(u.data(), Eigen::Vector3d::UnitY());
    Eigen::Matrix3d R;
    R << x, y, x.cross(y);
    return Eigen::AngleAxisd(R).angle();
  };
  std::vector<double> haar_angles, ball_angles;
  for (int i = 0; i < kDraws; ++i) {
    haar_angles.push_back(angle_of(haar, i));
    ball_angles.push_back(angle_of(ball, i));
  }
  // Haar on SO(3): the turn angle has CDF (theta - sin theta) / pi.
  EXPECT_LT(KsDistance(haar_angles, [](double t) { return (t - std::sin(t)) / std::numbers::pi; }), kKsBound);
  // Uniform in the ball of radius 0.5: (theta / 0.5)^3 is uniform.
  EXPECT_LT(KsDistance(ball_angles, [](double t) { return std::pow(t / 0.5, 3); }), kKsBound);
  EXPECT_LE(*std::max_element(ball_angles.begin(), ball_angles.end()), 0.5 + 1e-12);
}

Eigen::VectorXd Flat(const Eigen::Matrix3d& I) { return Eigen::Map<const Eigen::VectorXd>(I.data(), 9); }

Dispersion InertiaLaw() {
  Dispersion d;
  d.name = "inertia";
  d.kind = Dispersion::Kind::kInertia;
  d.moments_sigma = 0.3;
  d.rotation_sigma = 0.2;
  return d;
}

TEST(Dispersion, InertiasArePhysicalForEveryU) {
  const Dispersion d = InertiaLaw();
  ASSERT_EQ(d.Dimension(), 6);
  Eigen::Matrix3d I;
  I << 0.0926, 0, 0.1315, 0, 0.9053, 0, 0.1315, 0, 0.8451;  // B2a
  for (int i = 0; i < 2000; ++i) {
    // Ordinary draws, and far outside any sampler's reach (u up to +-40): a map, no redraws.
    const Eigen::VectorXd u = Normals(6, i) * (i % 2 == 0 ? 1.0 : 20.0);
    const Eigen::VectorXd flat = d.Map(u.data(), Flat(I));
    const Eigen::Matrix3d J = Eigen::Map<const Eigen::Matrix3d>(flat.data());
    EXPECT_LT((J - J.transpose()).norm(), 1e-15);
    const Eigen::Vector3d l = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(J).eigenvalues();
    ASSERT_GT(l[0], 0.0) << i;
    ASSERT_GE(l[0] + l[1], l[2] * (1 - 1e-12)) << i;
  }
}

TEST(Dispersion, InertiaAtUZeroIsTheNominalAndItsMomentsSpreadAsStated) {
  const Dispersion d = InertiaLaw();
  const Eigen::Matrix3d I = Eigen::Vector3d(2.0, 3.0, 4.0).asDiagonal();  // second moments 2.5, 1.5, 0.5
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(6);
  EXPECT_LT((d.Map(zero.data(), Flat(I)) - Flat(I)).norm(), 1e-14);
  // With no turn, moment x = s_y + s_z: each s scaled by 1 + 0.3 T, T truncated at 3 sd (variance
  // 0.97336): sd of I_xx = 0.3 sqrt(0.97336 (1.5^2 + 0.5^2)).
  Dispersion no_turn = d;
  no_turn.rotation_sigma = 0.0;
  double sum = 0, sum2 = 0;
  for (int i = 0; i < kDraws; ++i) {
    const Eigen::VectorXd flat = no_turn.Map(Normals(6, i).data(), Flat(I));
    sum += flat[0];
    sum2 += flat[0] * flat[0];
  }
  const double mean = sum / kDraws, sd = std::sqrt(sum2 / kDraws - mean * mean);
  const double expected_sd = 0.3 * std::sqrt(0.97336 * (1.5 * 1.5 + 0.5 * 0.5));
  EXPECT_NEAR(mean, 2.0, 4 * expected_sd / std::sqrt(kDraws));
  EXPECT_NEAR(sd, expected_sd, 0.05 * expected_sd);
}

TEST(Dispersion, NearbyUGiveNearbyValues) {
  // Each map is continuous (here: Lipschitz at the scale of a small step) at generic points.
  Dispersion cone;
  cone.kind = Dispersion::Kind::kDirection;
  cone.cone = 0.5;
  Dispersion ball;
  ball.kind = Dispersion::Kind::kRotation;
  ball.max_angle = 0.5;
  Dispersion trunc = Scalar(Dispersion::Kind::kTruncatedNormal);
  trunc.sigma = 1.0;
  trunc.low = -1.0;
  trunc.high = 2.0;
  const Eigen::Matrix3d I = Eigen::Vector3d(2.0, 3.0, 4.0).asDiagonal();
  struct Case {
    Dispersion law;
    Eigen::VectorXd nominal;
  };
  for (const Case& c : {Case{cone, Eigen::Vector3d(0, 0, 1)}, Case{ball, Eigen::Vector3d(1, 0, 0)}, Case{InertiaLaw(), Flat(I)},
                        Case{trunc, Eigen::VectorXd::Zero(1)}}) {
    for (int i = 0; i < 200; ++i) {
      const Eigen::VectorXd u = Normals(c.law.Dimension(), i);
      const Eigen::VectorXd step = 1e-7 * Normals(c.law.Dimension(), i + 1000);
      const double change = (c.law.Map(Eigen::VectorXd(u + step).data(), c.nominal) - c.law.Map(u.data(), c.nominal)).norm();
      EXPECT_LT(change, 1e-4 * std::max(1.0, c.nominal.norm())) << c.law.Describe() << " at draw " << i;
    }
  }
}

TEST(Dispersion, PerComponentScalarsConsumeOneNormalPerEntry) {
  Dispersion d = Scalar(Dispersion::Kind::kNormal);
  d.sigma = 1.0;
  d.size = 6;
  EXPECT_EQ(d.Dimension(), 1);
  const Eigen::VectorXd one = d.Map(std::vector<double>{0.25}.data(), Eigen::VectorXd::Zero(6));
  EXPECT_EQ(one, Eigen::VectorXd::Constant(6, 0.25));
  d.per_component = true;
  EXPECT_EQ(d.Dimension(), 6);
  const std::vector<double> u = {1, 2, 3, 4, 5, 6};
  EXPECT_EQ(d.Map(u.data(), Eigen::VectorXd::Zero(6)), Eigen::Map<const Eigen::VectorXd>(u.data(), 6));
}

}  // namespace
}  // namespace dasr
