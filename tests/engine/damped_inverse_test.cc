// The damped inverse of eq. (22) with ERRATA E3, and SDLS, against closed forms.
#include "math/damped_inverse.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <Eigen/SVD>
#include <cstdio>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "math/smallest_singular_value.h"
#include "planner/sdls.h"

namespace dasr {
namespace {

// A 6x6 matrix with the given singular values and random singular vectors.
SmallMatrix WithSingularValues(const Eigen::Matrix<double, 6, 1>& s, std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Matrix<double, 6, 6> a, b;
  for (int i = 0; i < 36; ++i) a(i) = n(rng), b(i) = n(rng);
  const Eigen::Matrix<double, 6, 6> U = Eigen::HouseholderQR<Eigen::Matrix<double, 6, 6>>(a).householderQ();
  const Eigen::Matrix<double, 6, 6> V = Eigen::HouseholderQR<Eigen::Matrix<double, 6, 6>>(b).householderQ();
  return U * s.asDiagonal() * V.transpose();
}

SmallVector RandomVector(int n, std::mt19937_64& rng) {
  std::normal_distribution<double> d(0.0, 1.0);
  SmallVector x(n);
  for (int i = 0; i < n; ++i) x[i] = d(rng);
  return x;
}

const DampingOptions kPaper{DampingSchedule::kPaperCosine, 0.05, 0.05};

TEST(DampedInverse, EqualsTheExactInverseWhenEverySingularValueExceedsXi) {
  std::mt19937_64 rng(1);
  for (double smallest : {0.051, 0.06, 0.5}) {  // 0.051: the LU shortcut's bound fails, the SVD runs
    Eigen::Matrix<double, 6, 1> s;
    s << 3, 2, 1, 0.7, 0.3, smallest;
    const SmallMatrix A = WithSingularValues(s, rng);
    const SmallVector x = RandomVector(6, rng);
    SmallVector y;
    const DampedInverseInfo info = ApplyDampedInverse(A, x, kPaper, &y);
    const SmallVector exact = A.fullPivLu().solve(x);
    EXPECT_LT((y - exact).norm(), 1e-12 * exact.norm()) << smallest;
    EXPECT_FALSE(info.damped);
    EXPECT_LE(info.sigma_min, smallest * (1 + 1e-12));
    if (info.sigma_min_exact) {
      EXPECT_NEAR(info.sigma_min, smallest, 1e-12);
    } else {  // the shortcut's bound 1 / |A^-1|_F, against an inverse from a full-pivoting LU
      const double bound = 1.0 / Eigen::MatrixXd(A).fullPivLu().inverse().norm();
      EXPECT_NEAR(info.sigma_min, bound, 1e-12 * bound) << smallest;
    }
  }
}

TEST(DampedInverse, IsContinuousInSigmaAtXi) {
  std::mt19937_64 rng(2);
  Eigen::Matrix<double, 6, 1> s;
  s << 3, 2, 1, 0.7, 0.3, 0.05;
  const SmallVector x = RandomVector(6, rng);
  std::mt19937_64 same(7);
  const SmallMatrix below = WithSingularValues(s - Eigen::Matrix<double, 6, 1>::Unit(5) * 1e-9, same);
  same.seed(7);
  const SmallMatrix above = WithSingularValues(s + Eigen::Matrix<double, 6, 1>::Unit(5) * 1e-9, same);
  SmallVector y_below, y_above;
  ApplyDampedInverse(below, x, kPaper, &y_below);
  ApplyDampedInverse(above, x, kPaper, &y_above);
  EXPECT_LT((y_below - y_above).norm(), 1e-6 * y_above.norm());
  EXPECT_DOUBLE_EQ(DampingSquared(0.05, true, kPaper), 0.0);  // (1 + cos pi) lambda_m^2 / 2 = 0
  EXPECT_DOUBLE_EQ(DampingSquared(0.0, true, kPaper), 0.05 * 0.05);  // lambda_m is the largest damping
}

TEST(DampedInverse, OutputNormIsBoundedBySigmaOverSigmaSquaredPlusLambdaSquared) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 0.1);
  for (int trial = 0; trial < 200; ++trial) {
    Eigen::Matrix<double, 6, 1> s;
    s << 2, 1, u(rng), u(rng), u(rng), 1e-9 * u(rng);
    const SmallMatrix A = WithSingularValues(s, rng);
    const SmallVector x = RandomVector(6, rng);
    SmallVector y;
    ApplyDampedInverse(A, x, kPaper, &y);
    double bound = 0.0;
    for (int i = 0; i < 6; ++i) bound = std::max(bound, s[i] / (s[i] * s[i] + DampingSquared(s[i], i == 5, kPaper)));
    EXPECT_LE(y.norm(), x.norm() * bound * (1 + 1e-9));
  }
}

TEST(DampedInverse, ConstantDampingEqualsTheClosedFormOfWampler) {
  std::mt19937_64 rng(4);
  Eigen::Matrix<double, 6, 1> s;
  s << 3, 2, 1, 0.2, 0.01, 0.0;
  const SmallMatrix A = WithSingularValues(s, rng);
  const SmallVector x = RandomVector(6, rng);
  SmallVector y;
  ApplyDampedInverse(A, x, {DampingSchedule::kConstant, 0.05, 0.05}, &y);
  const Eigen::Matrix<double, 6, 6> Ad = A;
  const Eigen::Matrix<double, 6, 1> closed =
      Ad.transpose() * (Ad * Ad.transpose() + 0.05 * 0.05 * Eigen::Matrix<double, 6, 6>::Identity()).inverse() *
      Eigen::Matrix<double, 6, 1>(x);
  EXPECT_LT((y - SmallVector(closed)).norm(), 1e-10 * closed.norm());
}

TEST(DampedInverse, RectangularMatricesGiveThePseudoInverse) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  SmallMatrix wide(3, 5), tall(3, 2);
  for (int i = 0; i < 15; ++i) wide(i) = n(rng);
  for (int i = 0; i < 6; ++i) tall(i) = n(rng);
  const SmallVector x = RandomVector(3, rng);
  SmallVector y;
  ApplyDampedInverse(wide, x, kPaper, &y);
  EXPECT_LT((wide * y - x).norm(), 1e-12);  // minimum-norm solution of an underdetermined system
  const Eigen::MatrixXd W = wide;
  EXPECT_LT((Eigen::VectorXd(y) - W.completeOrthogonalDecomposition().solve(Eigen::VectorXd(x))).norm(), 1e-12);
  ApplyDampedInverse(tall, x, kPaper, &y);
  const Eigen::MatrixXd T = tall;
  EXPECT_LT((Eigen::VectorXd(y) - T.colPivHouseholderQr().solve(Eigen::VectorXd(x))).norm(), 1e-12);  // least squares
}

// The route through A^T A against the SVD it replaces, for every schedule, in the regimes of its doc
// comment: random, sigma_min from 1e-8 to 1, clusters of equal small singular values, rank-deficient.
// y must agree to kTolGramRelative of |y|; sigma_min to the SVD's own round-off, kTolSigmaAbsolute sigma_max.
constexpr double kTolGramRelative = 1e-10;
constexpr double kTolSigmaAbsolute = 1e-14;

struct Agreement {
  double worst_y = 0.0, worst_sigma = 0.0;
  int cases = 0, by_svd = 0;  // by_svd: y identical to the SVD's to the bit, the fallback served
};

void ExpectAgreesWithTheSvd(const SmallMatrix& A, const SmallVector& x, const DampingOptions& options,
                            const std::string& what, Agreement* agreement) {
  SmallVector y, y_svd;
  const DampedInverseInfo info = ApplyDampedInverse(A, x, options, &y);
  const DampedInverseInfo svd = ApplyDampedInverseBySvd(A, x, options, &y_svd);
  const double sigma_max = SingularValues(A)[0];
  const double dy = (y - y_svd).norm() / y_svd.norm();
  ++agreement->cases;
  agreement->by_svd += (y.array() == y_svd.array()).all();
  agreement->worst_y = std::max(agreement->worst_y, dy);
  EXPECT_LE(dy, kTolGramRelative) << what << "\ny     = " << y.transpose() << "\nby SVD " << y_svd.transpose();
  const SmallVector s = SingularValues(A);
  const bool at_xi = ((s.array() - options.xi).abs() < 1e-12 * options.xi).any();  // the flag is round-off there
  if (!at_xi) {
    EXPECT_EQ(info.damped, svd.damped) << what;
  }
  if (info.sigma_min_exact) {  // else the LU shortcut served, with its bound
    const double dsigma = std::abs(info.sigma_min - svd.sigma_min) / sigma_max;
    agreement->worst_sigma = std::max(agreement->worst_sigma, dsigma);
    EXPECT_LE(dsigma, kTolSigmaAbsolute) << what << ": sigma_min " << info.sigma_min << " by SVD " << svd.sigma_min;
  }
}

const DampingOptions kSchedules[] = {{DampingSchedule::kPaperCosine, 0.05, 0.05},
                                     {DampingSchedule::kConstant, 0.05, 0.05},
                                     {DampingSchedule::kSmallestOnly, 0.05, 0.05},
                                     {DampingSchedule::kPaperCosine, 0.01, 0.2}};  // steep: L = 990

std::string Describe(const Eigen::Matrix<double, 6, 1>& s, const DampingOptions& o) {
  std::ostringstream out;
  out << "schedule " << static_cast<int>(o.schedule) << " xi " << o.xi << " lambda_m " << o.lambda_m << ", singular values "
      << s.transpose();
  return out.str();
}

void Print(const char* regime, const Agreement& a) {
  std::printf("agreement: Gram route vs JacobiSVD, %s: %d cases, %d by the SVD fallback; worst |dy|/|y| %.2e, "
              "worst |d sigma_min| / sigma_max %.2e\n", regime, a.cases, a.by_svd, a.worst_y, a.worst_sigma);
}

TEST(DampedInverse, TheGramRouteEqualsTheSvdAtRandomMatrices) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> n(0.0, 1.0);
  Agreement agreement;
  for (int trial = 0; trial < 500; ++trial) {
    for (const DampingOptions& options : kSchedules) {
      for (int size : {3, 6}) {
        SmallMatrix A(size, size);
        for (int i = 0; i < size * size; ++i) A(i) = 0.1 * n(rng);  // sigma_min often below xi
        ExpectAgreesWithTheSvd(A, RandomVector(size, rng), options, "random", &agreement);
      }
    }
  }
  Print("random 3x3 and 6x6", agreement);
}

TEST(DampedInverse, TheGramRouteEqualsTheSvdNearSingularInClustersAndAtRankLoss) {
  std::mt19937_64 rng(12);
  std::vector<Eigen::Matrix<double, 6, 1>> spectra;
  for (double smallest = 1e-8; smallest <= 1.0; smallest *= 3.0) {
    Eigen::Matrix<double, 6, 1> s;
    s << 3, 2, 1, 0.7, 0.3, smallest;
    spectra.push_back(s);
  }
  for (double cluster : {1e-6, 1e-3, 0.01, 0.04, 0.049999, 0.05, 0.0500001, 0.2}) {
    Eigen::Matrix<double, 6, 1> two, three, near;
    two << 3, 2, 1, 0.7, cluster, cluster;
    three << 3, 2, 1, cluster, cluster, cluster;
    near << 3, 2, 1, 0.7, cluster * (1 + 1e-9), cluster;
    spectra.insert(spectra.end(), {two, three, near});
  }
  for (int zeros = 1; zeros <= 3; ++zeros) {
    Eigen::Matrix<double, 6, 1> s;
    s << 3, 2, 1, 0.7, 0.3, 0.1;
    s.tail(zeros).setZero();
    spectra.push_back(s);
  }
  Agreement agreement;
  for (const Eigen::Matrix<double, 6, 1>& s : spectra) {
    for (const DampingOptions& options : kSchedules) {
      for (int trial = 0; trial < 20; ++trial) {
        ExpectAgreesWithTheSvd(WithSingularValues(s, rng), RandomVector(6, rng), options, Describe(s, options), &agreement);
      }
    }
  }
  Print("controlled singular values", agreement);
}

TEST(DampedInverse, TheSvdServesWhereTheGramRouteIsNotAccurate) {
  std::mt19937_64 rng(13);
  auto served_by_svd = [&](const Eigen::Matrix<double, 6, 1>& s, const DampingOptions& options) {
    const SmallMatrix A = WithSingularValues(s, rng);
    const SmallVector x = RandomVector(6, rng);
    SmallVector y, y_svd;
    ApplyDampedInverse(A, x, options, &y);
    ApplyDampedInverseBySvd(A, x, options, &y_svd);
    return (y.array() == y_svd.array()).all();
  };
  Eigen::Matrix<double, 6, 1> tiny, cluster, lone;
  tiny << 3, 2, 1, 0.7, 0.3, 1e-4;
  cluster << 3, 2, 1, 0.7, 0.01, 0.01;
  lone << 3, 2, 1, 0.7, 0.06, 0.01;
  // lambda_m = 0: the exact inverse of a matrix with sigma_min = 1e-4 (estimate eps 9 / 1e-8 = 2e-7).
  EXPECT_TRUE(served_by_svd(tiny, {DampingSchedule::kPaperCosine, 0.05, 0.0}));
  EXPECT_FALSE(served_by_svd(tiny, {DampingSchedule::kPaperCosine, 0.05, 0.05}));
  // kSmallestOnly with two singular values below xi: which one is "the smallest" is not a function of A^T A.
  EXPECT_TRUE(served_by_svd(cluster, {DampingSchedule::kSmallestOnly, 0.05, 0.05}));
  EXPECT_FALSE(served_by_svd(lone, {DampingSchedule::kSmallestOnly, 0.05, 0.05}));
  EXPECT_FALSE(served_by_svd(cluster, {DampingSchedule::kPaperCosine, 0.05, 0.05}));  // a cluster is fine there
}

TEST(Sdls, FarFromSingularAndForSmallStepsItIsTheExactInverse) {
  std::mt19937_64 rng(6);
  Eigen::Matrix<double, 6, 1> s;
  s << 3, 2, 1, 0.7, 0.5, 0.4;
  const SmallMatrix J = WithSingularValues(s, rng);
  const SmallVector x = RandomVector(6, rng) * 0.1;
  DampedInverseInfo info;
  const SmallVector y = ApplySdls(J, x, 1e-3, M_PI / 4, &info);
  const SmallVector exact = J.fullPivLu().solve(x);
  EXPECT_FALSE(info.damped);
  EXPECT_LT((y - exact).norm(), 1e-12 * exact.norm());
}

TEST(Sdls, ClampsEachJointStepAtGammaMax) {
  std::mt19937_64 rng(7);
  Eigen::Matrix<double, 6, 1> s;
  s << 3, 2, 1, 0.7, 0.5, 1e-6;
  const SmallMatrix J = WithSingularValues(s, rng);
  const SmallVector x = RandomVector(6, rng);
  DampedInverseInfo info;
  const double h = 1e-3, gamma_max = M_PI / 4;
  const SmallVector y = ApplySdls(J, x, h, gamma_max, &info);
  EXPECT_TRUE(info.damped);
  EXPECT_LE((y * h).cwiseAbs().maxCoeff(), gamma_max * (1 + 1e-12));
  EXPECT_NEAR(info.sigma_min, 1e-6, 1e-12);
}

// SmallestSingularValue3 against Eigen's JacobiSVD, in three regimes: identity and zero, random
// (condition numbers up to 1e3), near-singular and with two singular values that coincide.
constexpr double kTolSigmaRelative = 1e-12;

Eigen::Matrix3d With3SingularValues(const Eigen::Vector3d& s, std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Matrix3d a, b;
  for (int i = 0; i < 9; ++i) a(i) = n(rng), b(i) = n(rng);
  const Eigen::Matrix3d U = Eigen::HouseholderQR<Eigen::Matrix3d>(a).householderQ();
  const Eigen::Matrix3d V = Eigen::HouseholderQR<Eigen::Matrix3d>(b).householderQ();
  return U * s.asDiagonal() * V.transpose();
}

double SvdSmallest(const Eigen::Matrix3d& A) { return Eigen::JacobiSVD<Eigen::Matrix3d>(A).singularValues()[2]; }

TEST(SmallestSingularValue3, IsExactAtTheIdentityAndZero) {
  EXPECT_EQ(SmallestSingularValue3(Eigen::Matrix3d::Identity()), 1.0);
  EXPECT_EQ(SmallestSingularValue3(Eigen::Matrix3d::Zero()), 0.0);
  EXPECT_NEAR(SmallestSingularValue3(Eigen::Vector3d(4.0, 0.5, 2.0).asDiagonal()), 0.5, 0.5 * kTolSigmaRelative);
}

TEST(SmallestSingularValue3, EqualsTheSvdsAtRandomMatrices) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  double worst = 0.0;
  for (int trial = 0; trial < 2000; ++trial) {
    Eigen::Matrix3d A;
    for (int i = 0; i < 9; ++i) A(i) = n(rng);
    const double svd = SvdSmallest(A);
    if (svd < 1e-3 * Eigen::JacobiSVD<Eigen::Matrix3d>(A).singularValues()[0]) continue;  // the next test's regime
    const double ours = SmallestSingularValue3(A);
    worst = std::max(worst, std::abs(ours - svd) / svd);
    ASSERT_NEAR(ours, svd, kTolSigmaRelative * svd) << "A =\n" << A;
  }
  std::printf("agreement: SmallestSingularValue3 vs JacobiSVD, random 3x3: worst relative difference %.3e\n", worst);
}

TEST(SmallestSingularValue3, EqualsTheSvdsNearSingularAndWithARepeatedValue) {
  std::mt19937_64 rng(8);
  // (3, 1, 0.9994) and (3, 1, 0.9996): either side of the switch to the SVD at a relative gap of 1e-3 in sigma^2.
  for (const Eigen::Vector3d& s : {Eigen::Vector3d(5.0, 2.0, 0.05), Eigen::Vector3d(5.0, 2.0, 1e-3), Eigen::Vector3d(3.0, 1.0, 1.0),
                                   Eigen::Vector3d(3.0, 1.0, 0.9994), Eigen::Vector3d(3.0, 1.0, 0.9996), Eigen::Vector3d(3.0, 1.0, 0.99),
                                   Eigen::Vector3d(3.0, 3.0, 1.0), Eigen::Vector3d(2.0, 2.0, 2.0)}) {
    for (int trial = 0; trial < 100; ++trial) {
      const Eigen::Matrix3d A = With3SingularValues(s, rng);
      const double svd = SvdSmallest(A);
      // Round-off in A itself moves sigma_min by about eps |A|: relative to it, eps times the condition number.
      const double tol = kTolSigmaRelative * svd * std::max(1.0, s[0] / s[2] / 100.0);
      ASSERT_NEAR(SmallestSingularValue3(A), svd, tol) << "singular values " << s.transpose();
    }
  }
}

}  // namespace
}  // namespace dasr
