// The damped inverse of eq. (22) with ERRATA E3, and SDLS, against closed forms.
#include "math/damped_inverse.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "math/smallest_singular_value.h"
#include "planner/sdls.h"

namespace dasr {
namespace {

// A square matrix with the given singular values and random singular vectors.
SmallMatrix WithSingularValues(const SmallVector& s, std::mt19937_64& rng) {
  const Eigen::Index n = s.size();
  std::normal_distribution<double> d(0.0, 1.0);
  Eigen::MatrixXd a(n, n), b(n, n);
  for (Eigen::Index i = 0; i < n * n; ++i) a(i) = d(rng), b(i) = d(rng);
  const Eigen::MatrixXd U = Eigen::HouseholderQR<Eigen::MatrixXd>(a).householderQ();
  const Eigen::MatrixXd V = Eigen::HouseholderQR<Eigen::MatrixXd>(b).householderQ();
  return U * Eigen::VectorXd(s).asDiagonal() * V.transpose();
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
  for (double smallest : {0.051, 0.06, 0.5}) {  // 0.051: the shortcut's bound fails, the Jacobi route runs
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

// The planner's wheel inverse of eq. (29) (planner.h, wheel_inverse_B_): for a rotation R, the
// damped inverse of R W is W^# R^T, W^# formed column by column as W^# e_i. Square W above, across
// and below xi (damped), and a 3 x 2 W (two wheels).
TEST(DampedInverse, OfATurnedMatrixIsTheMatrixsDampedInverseAfterTurningBack) {
  std::mt19937_64 rng(29);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<SmallMatrix> matrices;
  for (double sigma_min : {0.5, 0.06, 0.04, 1e-3, 0.0}) {
    SmallVector s(3);
    s << 1.2, 0.7, sigma_min;
    matrices.push_back(WithSingularValues(s, rng));
  }
  SmallMatrix tall(3, 2);
  for (int i = 0; i < 6; ++i) tall(i) = n(rng);
  matrices.push_back(tall);
  for (const SmallMatrix& W : matrices) {
    SmallMatrix W_inverse(W.cols(), 3);
    for (int i = 0; i < 3; ++i) {
      SmallVector column;
      ApplyDampedInverse(W, Eigen::Vector3d::Unit(i), kPaper, &column);
      W_inverse.col(i) = column;
    }
    for (int trial = 0; trial < 20; ++trial) {
      const Eigen::Matrix3d R = Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized().toRotationMatrix();
      const Eigen::Vector3d x(n(rng), n(rng), n(rng));
      SmallVector y;
      ApplyDampedInverse(R * W, x, kPaper, &y);
      const SmallVector turned_back = W_inverse * (R.transpose() * x);
      EXPECT_LT((y - turned_back).norm(), 1e-12 * (1.0 + y.norm())) << "sigma_min " << SingularValues(W).minCoeff();
    }
  }
}

// The one-sided Jacobi route against the SVD it replaces (ApplyDampedInverseBySvd, Eigen's JacobiSVD),
// for every schedule, cold and warm-started: random, sigma_min from 1e-12 to 1, clusters of equal
// singular values, rank loss, slowly moving sequences through the singular region, sudden jumps.
//
// Tolerance. Both are backward stable: each is the exact map of a matrix within a few eps |A| of A.
// The map A -> y = V f(S) U^T x, f(sigma) = sigma / (sigma^2 + lambda(sigma)^2), moves under a
// perturbation dA by at most K |dA| |x| (Daleckii-Krein, through the symmetric dilation of A), where K
// is the largest divided difference of f, extended oddly, over the singular values: |f_i - f_j| / |s_i - s_j|,
// (f_i + f_j) / (s_i + s_j), |f'(s_i)| and f_i / s_i = 1 / (s_i^2 + lambda_i^2). So
// |y - y_svd| <= kTolRoundoff eps sigma_max K |x|, with kTolRoundoff = 64: a few eps per operation of an
// n = 6 matrix product, for each computation. Relative to |y| that is 1e-14 far from the singular
// region and grows with the conditioning (1e-4 for the exact inverse at sigma_min = 1e-12 sigma_max); a
// wrong damping or a lost singular direction moves y by O(|y|). Where K is infinite (kSmallestOnly with
// a tie at the smallest: "the smallest" of a cluster is arbitrary, y is not a function of A) only
// sigma_min is compared. sigma_min must agree to kTolSigmaAbsolute sigma_max (Weyl: |d sigma| <= |dA|).
constexpr double kTolRoundoff = 64.0;
constexpr double kTolSigmaAbsolute = 1e-14;
constexpr double kEps = std::numeric_limits<double>::epsilon();

// f(sigma) = sigma / (sigma^2 + lambda^2) (eq. 22, ERRATA E3), 0 where the denominator is 0, as
// ApplyDampedInverseBySvd has it.
double Gain(double sigma, bool smallest, const DampingOptions& options) {
  const double denominator = sigma * sigma + DampingSquared(sigma, smallest, options);
  return denominator > 0.0 ? sigma / denominator : 0.0;
}

// K above, for the singular values s (descending: the last is the smallest, whose gain differs under
// kSmallestOnly), each known to +-delta: divided differences are taken at the worst point of that margin,
// so that K is infinite where sigma_i may be 0 undamped (the exact inverse of a rank-deficient matrix).
double MapCondition(const SmallVector& s, const DampingOptions& options, double delta) {
  const Eigen::Index n = s.size();
  auto f = [&](double sigma, Eigen::Index i) { return Gain(sigma, i == n - 1, options); };  // f_i's function
  auto slope = [&](double sigma, Eigen::Index i) {  // by a central difference (f is C^1 but at xi)
    const double h = 1e-6 * std::max(sigma, options.xi), low = std::max(sigma - h, 0.0);
    return std::abs(f(sigma + h, i) - f(low, i)) / (sigma + h - low);
  };
  auto over_sigma = [&](double sigma, Eigen::Index i) {  // f / sigma = 1 / (sigma^2 + lambda^2)
    return sigma > 0.0 ? f(sigma, i) / sigma : 1.0 / DampingSquared(0.0, i == n - 1, options);
  };
  double k = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double low = std::max(s[i] - delta, 0.0);
    k = std::max({k, slope(s[i], i), slope(low, i), over_sigma(s[i], i), over_sigma(low, i)});
    for (Eigen::Index j = i + 1; j < n; ++j) {
      // f_i - f_j: along f_i's function from s_j to s_i, plus the jump to f_j's function at s_j.
      const double gap = s[i] - s[j];
      const double along = gap > 1e-6 * s[i] ? std::abs(f(s[i], i) - f(s[j], i)) / gap
                                             : std::max(slope(s[i], i), slope(s[j], i));
      const double jump = std::abs(f(s[j], i) - f(s[j], j));
      const double margin_gap = std::max(gap - 2.0 * delta, 0.0);
      k = std::max(k, jump > 0.0 ? along + jump / margin_gap : along);  // infinite at a tie of unequal gains
      if (s[i] + s[j] > 0.0) k = std::max(k, (f(s[i], i) + f(s[j], j)) / (s[i] + s[j]));
    }
  }
  return k;
}

struct Agreement {
  double worst_ratio = 0.0;  // |y - y_svd| / (eps sigma_max K |x|)
  double worst_y = 0.0;      // |y - y_svd| / |y_svd|
  double worst_sigma = 0.0;  // |d sigma_min| / sigma_max
  int cases = 0, by_svd = 0, ill_posed = 0;  // by_svd: the SVD fallback served
  std::string worst_case;                     // where worst_ratio was
};

// Returns ApplyDampedInverse's y.
SmallVector ExpectAgreesWithTheSvd(const SmallMatrix& A, const SmallVector& x, const DampingOptions& options,
                                   const std::string& what, Agreement* agreement, DampedInverseState* state = nullptr) {
  DampedInverseState cold;  // a cold start, and a way to see whether the SVD fallback served
  if (state == nullptr) state = &cold;
  SmallVector y, y_svd;
  const DampedInverseInfo info = ApplyDampedInverse(A, x, options, &y, state);
  const DampedInverseInfo svd = ApplyDampedInverseBySvd(A, x, options, &y_svd);
  const SmallVector s = SingularValues(A);
  const double sigma_max = s[0];
  ++agreement->cases;
  agreement->by_svd += info.sigma_min_exact && state->size == 0;  // the fallback leaves the state cold
  const double bound = kTolRoundoff * kEps * sigma_max * MapCondition(s, options, kTolSigmaAbsolute * sigma_max) * x.norm();
  if (std::isfinite(bound)) {
    const double dy = (y - y_svd).norm();
    if (dy / (bound / kTolRoundoff) > agreement->worst_ratio) {
      agreement->worst_ratio = dy / (bound / kTolRoundoff);
      agreement->worst_case = what;
    }
    agreement->worst_y = std::max(agreement->worst_y, dy / y_svd.norm());
    EXPECT_LE(dy, bound) << what << "\ny     = " << y.transpose() << "\nby SVD " << y_svd.transpose();
  } else {
    ++agreement->ill_posed;
  }
  const bool at_xi = ((s.array() - options.xi).abs() < 1e-12 * options.xi).any();  // the flag is round-off there
  if (!at_xi) {
    EXPECT_EQ(info.damped, svd.damped) << what;
  }
  if (info.sigma_min_exact) {  // else the Gauss-Jordan shortcut served, with its bound
    const double dsigma = std::abs(info.sigma_min - svd.sigma_min) / sigma_max;
    agreement->worst_sigma = std::max(agreement->worst_sigma, dsigma);
    EXPECT_LE(dsigma, kTolSigmaAbsolute) << what << ": sigma_min " << info.sigma_min << " by SVD " << svd.sigma_min;
  }
  return y;
}

const DampingOptions kSchedules[] = {{DampingSchedule::kPaperCosine, 0.05, 0.05},
                                     {DampingSchedule::kConstant, 0.05, 0.05},
                                     {DampingSchedule::kSmallestOnly, 0.05, 0.05},
                                     {DampingSchedule::kPaperCosine, 0.01, 0.2},   // steep: |d lambda^2 / d sigma^2| 990
                                     {DampingSchedule::kPaperCosine, 0.05, 0.0}};  // the exact inverse

std::string Describe(const DampingOptions& o) {
  std::ostringstream out;
  out << "schedule " << static_cast<int>(o.schedule) << " xi " << o.xi << " lambda_m " << o.lambda_m;
  return out.str();
}

std::string Describe(const SmallVector& s, const DampingOptions& o) {
  std::ostringstream out;
  out << Describe(o) << ", singular values " << s.transpose();
  return out.str();
}

void Print(const char* regime, const Agreement& a) {
  std::printf("agreement: Jacobi route vs JacobiSVD, %s: %d cases, %d by the SVD fallback, %d ill-posed; worst |dy| "
              "%.2f eps sigma_max K |x| (%s), worst |dy|/|y| %.2e, worst |d sigma_min| / sigma_max %.2e\n",
              regime, a.cases, a.by_svd, a.ill_posed, a.worst_ratio, a.worst_case.c_str(), a.worst_y, a.worst_sigma);
}

TEST(DampedInverse, TheJacobiRouteEqualsTheSvdAtRandomMatrices) {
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
  Print("random 3x3 and 6x6, cold", agreement);
  EXPECT_EQ(agreement.by_svd, 0);
  EXPECT_EQ(agreement.ill_posed, 0);
}

// The spectra of the controlled regimes, of size 6, or 3 from the first and the last two of those.
std::vector<SmallVector> ControlledSpectra(int size) {
  std::vector<SmallVector> spectra;
  auto add = [&](std::initializer_list<double> six) {
    SmallVector s(6);
    std::copy(six.begin(), six.end(), s.data());
    if (size == 6) {
      spectra.push_back(s);
    } else {
      spectra.push_back(SmallVector(3));
      spectra.back() << s[0], s[4], s[5];
    }
  };
  for (double smallest = 1e-12; smallest <= 1.0; smallest *= 3.0) add({3, 2, 1, 0.7, 0.3, smallest});
  for (double cluster : {1e-6, 1e-3, 0.01, 0.04, 0.049999, 0.05, 0.0500001, 0.2}) {
    add({3, 2, 1, 0.7, cluster, cluster});
    add({3, 2, 1, cluster, cluster, cluster});
    add({3, 2, 1, 0.7, cluster * (1 + 1e-9), cluster});
    add({3, 2, 1, 0.7, cluster * (1 + 1e-4), cluster});
  }
  add({1, 1, 1, 1, 1, 1});
  add({0.01, 0.01, 0.01, 0.01, 0.01, 0.01});
  for (double zero : {0.0, 1e-300}) {
    add({3, 2, 1, 0.7, 0.3, zero});
    add({3, 2, 1, 0.7, zero, zero});
    add({3, 2, 1, zero, zero, zero});
  }
  return spectra;
}

TEST(DampedInverse, TheJacobiRouteEqualsTheSvdNearSingularInClustersAndAtRankLoss) {
  std::mt19937_64 rng(12);
  for (int size : {6, 3}) {
    Agreement agreement;
    for (const SmallVector& s : ControlledSpectra(size)) {
      for (const DampingOptions& options : kSchedules) {
        for (int trial = 0; trial < 20; ++trial) {
          ExpectAgreesWithTheSvd(WithSingularValues(s, rng), RandomVector(size, rng), options,
                                 Describe(s, options), &agreement);
        }
      }
    }
    Print(size == 6 ? "controlled singular values, 6x6, cold" : "controlled singular values, 3x3, cold", agreement);
    EXPECT_EQ(agreement.by_svd, 0);
  }
}
// An orthogonal n x n matrix that moves smoothly with t: Q0 times the Cayley transform of t W, W skew.
struct MovingRotation {
  Eigen::MatrixXd Q0, W;
  MovingRotation(int n, double rate, std::mt19937_64& rng) {
    std::normal_distribution<double> d(0.0, 1.0);
    Eigen::MatrixXd a(n, n), w(n, n);
    for (int i = 0; i < n * n; ++i) a(i) = d(rng), w(i) = d(rng);
    Q0 = Eigen::HouseholderQR<Eigen::MatrixXd>(a).householderQ();
    W = rate * (w - w.transpose()) / 2.0;
  }
  Eigen::MatrixXd At(double t) const {
    const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(W.rows(), W.cols());
    return Q0 * (I - t * W).partialPivLu().solve(I + t * W);
  }
};

// Singular values along a path through the singular region, at t in [0, 1]: the smallest falls from
// 0.2 to 1e-7 at t = 0.5 and rises again; the next falls from 0.3 to 0.05 and crosses it near t = 0.93.
SmallVector PathSpectrum(int n, double t) {
  SmallVector s(6);
  s << 3, 2, 1 + 0.2 * t, 0.7, 0.3 - 0.25 * t, 1e-7 + 0.8 * (t - 0.5) * (t - 0.5);
  return n == 6 ? s : SmallVector(s.tail(3));
}

// The warm-started route, as the planner calls it (one state per matrix), along a path of 2000 steps
// through the singular region, with a jump to an unrelated matrix for one call at step 1000: every
// call agrees with the SVD to kTolRoundoff, and a second run of the same calls gives the same bits.
TEST(DampedInverse, WarmStartsAlongAMovingPathAndAfterAJumpEqualTheSvd) {
  constexpr int kSteps = 2000;
  for (int size : {6, 3}) {
    for (const DampingOptions& options : kSchedules) {
      std::mt19937_64 rng(14);
      const MovingRotation U(size, 1.0, rng), V(size, 1.5, rng);
      std::vector<SmallMatrix> path;
      for (int k = 0; k < kSteps; ++k) {
        const double t = static_cast<double>(k) / kSteps;
        path.push_back(U.At(t) * Eigen::VectorXd(PathSpectrum(size, t)).asDiagonal() * V.At(t).transpose());
      }
      std::normal_distribution<double> n(0.0, 1.0);
      for (int i = 0; i < size * size; ++i) path[kSteps / 2](i) = 0.1 * n(rng);
      std::vector<SmallVector> x;
      for (int k = 0; k < kSteps; ++k) x.push_back(RandomVector(size, rng));
      Agreement agreement;
      std::vector<SmallVector> first;
      DampedInverseState state;
      for (int k = 0; k < kSteps; ++k) {
        const std::string what = "step " + std::to_string(k) + ", " + Describe(SingularValues(path[k]), options);
        first.push_back(ExpectAgreesWithTheSvd(path[k], x[k], options, what, &agreement, &state));
      }
      DampedInverseState replay;
      int identical = 0;
      for (int k = 0; k < kSteps; ++k) {
        SmallVector y;
        ApplyDampedInverse(path[k], x[k], options, &y, &replay);
        identical += (y.array() == first[k].array()).all();
      }
      EXPECT_EQ(identical, kSteps);
      const std::string regime =
          "moving path, " + std::to_string(size) + "x" + std::to_string(size) + ", warm, " + Describe(options);
      Print(regime.c_str(), agreement);
      EXPECT_EQ(agreement.by_svd, 0);
    }
  }
}

// Scaled by 1e+-30 (xi and lambda_m with it) the Jacobi route serves; by 1e+-140 its squared column
// norms would under- or overflow, and the SVD serves.
TEST(DampedInverse, AtExtremeScalesTheSvdServes) {
  std::mt19937_64 rng(15);
  SmallVector s(6);
  s << 3, 2, 1, 0.7, 0.3, 0.01;
  for (double scale : {1e-140, 1e-30, 1e30, 1e140}) {
    Agreement agreement;
    std::ostringstream what;
    what << "scale " << scale;
    const DampingOptions options{DampingSchedule::kPaperCosine, 0.05 * scale, 0.05 * scale};
    for (int trial = 0; trial < 20; ++trial) {
      ExpectAgreesWithTheSvd(SmallMatrix(scale * WithSingularValues(s, rng)), RandomVector(6, rng), options,
                             what.str(), &agreement);
    }
    EXPECT_EQ(agreement.by_svd, std::abs(std::log10(scale)) > 100 ? 20 : 0) << scale;
  }
}

TEST(DampedInverse, ANonFiniteMatrixGivesNaNAndLeavesTheStateCold) {
  std::mt19937_64 rng(16);
  SmallVector s(6);
  s << 3, 2, 1, 0.7, 0.3, 0.01;
  SmallMatrix A = WithSingularValues(s, rng);
  const SmallVector x = RandomVector(6, rng);
  DampedInverseState state;
  SmallVector y;
  ApplyDampedInverse(A, x, kPaper, &y, &state);
  EXPECT_EQ(state.size, 6);
  A(2, 3) = std::numeric_limits<double>::quiet_NaN();
  const DampedInverseInfo info = ApplyDampedInverse(A, x, kPaper, &y, &state);
  EXPECT_TRUE(y.array().isNaN().all());
  EXPECT_TRUE(std::isnan(info.sigma_min));
  EXPECT_EQ(state.size, 0);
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
