// Sampling designs against what they claim: integration error, purity, the random design's formula,
// standard-normal marginals, Sobol' stratification and Boost's sequence, LHS strata, O(1) memory.
#include "campaign/sampling_design.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <boost/math/distributions/normal.hpp>
#include <boost/random/sobol.hpp>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <malloc.h>
#include <numeric>
#include <random>
#include <thread>

namespace dasr {
namespace {

const boost::math::normal kStandardNormal(0.0, 1.0);
constexpr int kHeadlinePoints = 4096;
constexpr int kSeeds = 20;
const DesignKind kAllDesigns[] = {DesignKind::kRandom, DesignKind::kSobol, DesignKind::kLatinHypercube};

std::vector<InputBlock> Blocks(int d) { return {{"robot.base.mass_kg", 1}, {"plant.noise", d - 1}}; }

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

// Median over kSeeds designs of |mean of f over the design's n points - exact mean|.
template <typename F>
double MedianError(DesignKind kind, int d, int n, F f, double exact) {
  std::vector<double> errors;
  Eigen::VectorXd u;
  for (int s = 1; s <= kSeeds; ++s) {
    const SamplingDesign design(kind, 1000 + s, Blocks(d), n);
    double sum = 0;
    for (int i = 0; i < n; ++i) {
      design.Point(i, &u);
      sum += f(u);
    }
    errors.push_back(std::abs(sum / n - exact));
  }
  return Median(errors);
}

// |mean error| of `kind` over random's, each the median over kSeeds seeds, printed.
template <typename F>
double ErrorRatio(const char* what, DesignKind kind, int d, F f, double exact) {
  const double random = MedianError(DesignKind::kRandom, d, kHeadlinePoints, f, exact);
  const double other = MedianError(kind, d, kHeadlinePoints, f, exact);
  std::printf("%s vs random error ratio at %d points: %.1f (median over %d seeds; %s, d = %d: random %.3g, %s %.3g)\n",
              ToString(kind), kHeadlinePoints, random / other, kSeeds, what, d, random, ToString(kind), other);
  return random / other;
}

// The headline: a smooth bounded integrand with decaying weights (a Gaussian peak, smooth in x too),
// f(u) = exp(-sum_j u_j^2 / (2 j)), j = 1..d, E f = prod_j (1 + 1/j)^(-1/2).
TEST(SamplingDesign, SobolErrorIsTenTimesSmallerThanRandomAt4096Points) {
  constexpr int d = 8;
  const auto f = [](const Eigen::VectorXd& u) {
    double s = 0;
    for (int j = 0; j < u.size(); ++j) s += u[j] * u[j] / (2.0 * (j + 1));
    return std::exp(-s);
  };
  double exact = 1;
  for (int j = 1; j <= d; ++j) exact /= std::sqrt(1.0 + 1.0 / j);
  EXPECT_GE(ErrorRatio("Gaussian peak", DesignKind::kSobol, d, f, exact), 10.0);
}

// A lognormal (the geometric-average option of QMC's finance examples), unbounded in x:
// f(u) = exp(sum_j u_j / (2 j)), E f = exp(sum_j 1 / (8 j^2)).
TEST(SamplingDesign, SobolErrorIsTenTimesSmallerOnALognormal) {
  constexpr int d = 8;
  const auto f = [](const Eigen::VectorXd& u) {
    double s = 0;
    for (int j = 0; j < u.size(); ++j) s += u[j] / (2.0 * (j + 1));
    return std::exp(s);
  };
  double exact = 0;
  for (int j = 1; j <= d; ++j) exact += 1.0 / (8.0 * j * j);
  EXPECT_GE(ErrorRatio("lognormal", DesignKind::kSobol, d, f, std::exp(exact)), 10.0);
}

// The limit: prod_j cos(u_j), E = exp(-d / 2), oscillates without end towards the faces of the cube
// (unbounded variation in x), so the gain is small; still a gain.
TEST(SamplingDesign, SobolStillBeatsRandomOnAProductOfCosines) {
  constexpr int d = 6;
  const auto f = [](const Eigen::VectorXd& u) { return u.array().cos().prod(); };
  EXPECT_GE(ErrorRatio("product of cosines", DesignKind::kSobol, d, f, std::exp(-0.5 * d)), 1.5);
}

// Additive: f(u) = sum_j exp(u_j / 2) / j, E f = exp(1/8) sum_j 1 / j. LHS removes the additive part
// of the variance, so its error is far below random's.
TEST(SamplingDesign, LatinHypercubeBeatsRandomOnAnAdditiveFunction) {
  constexpr int d = 8;
  const auto f = [](const Eigen::VectorXd& u) {
    double s = 0;
    for (int j = 0; j < u.size(); ++j) s += std::exp(0.5 * u[j]) / (j + 1);
    return s;
  };
  double exact = 0;
  for (int j = 1; j <= d; ++j) exact += std::exp(0.125) / j;
  EXPECT_GE(ErrorRatio("additive", DesignKind::kLatinHypercube, d, f, exact), 10.0);
}

// Points computed in order, in shuffled order and from four threads are bit-identical.
TEST(SamplingDesign, PointIsAPureFunctionOfTheTrial) {
  constexpr int n = 2000, d = 7;
  for (const DesignKind kind : kAllDesigns) {
    SCOPED_TRACE(ToString(kind));
    const SamplingDesign design(kind, 42, Blocks(d), n);
    std::vector<Eigen::VectorXd> in_order(n), shuffled(n), threaded(n);
    for (int i = 0; i < n; ++i) design.Point(i, &in_order[i]);
    std::vector<int> order(n);
    std::iota(order.begin(), order.end(), 0);
    std::shuffle(order.begin(), order.end(), std::mt19937(7));
    for (const int i : order) design.Point(i, &shuffled[i]);
    std::vector<std::thread> threads;
    for (int t = 0; t < 4; ++t)
      threads.emplace_back([&, t] {
        for (int i = n - 1 - t; i >= 0; i -= 4) design.Point(i, &threaded[i]);
      });
    for (std::thread& t : threads) t.join();
    const SamplingDesign again(kind, 42, Blocks(d), n);
    Eigen::VectorXd u;
    for (int i = 0; i < n; ++i) {
      ASSERT_EQ(in_order[i].size(), d);
      ASSERT_EQ(std::memcmp(in_order[i].data(), shuffled[i].data(), d * sizeof(double)), 0) << "trial " << i;
      ASSERT_EQ(std::memcmp(in_order[i].data(), threaded[i].data(), d * sizeof(double)), 0) << "trial " << i;
      again.Point(i, &u);
      ASSERT_EQ(std::memcmp(in_order[i].data(), u.data(), d * sizeof(double)), 0) << "trial " << i;
    }
    // Another seed is another design.
    const SamplingDesign other(kind, 43, Blocks(d), n);
    other.Point(5, &u);
    EXPECT_NE(u, in_order[5]);
  }
}

TEST(SamplingDesign, RandomDesignIsTheHarnessPerInputStream) {
  const std::vector<InputBlock> blocks = {{"robot.base.mass_kg", 1}, {"empty", 0}, {"disturbances[0].linear_impulse_Ns", 3}};
  const SamplingDesign design(DesignKind::kRandom, 9, blocks, 100);
  ASSERT_EQ(design.dimension(), 4);
  Eigen::VectorXd u, x;
  for (const int i : {0, 1, 57, 99}) {
    design.Point(i, &u);
    design.UniformPoint(i, &x);
    const double expected[] = {CounterRng(9, "robot.base.mass_kg", i).Uniform(0),
                               CounterRng(9, "disturbances[0].linear_impulse_Ns", i).Uniform(0),
                               CounterRng(9, "disturbances[0].linear_impulse_Ns", i).Uniform(1),
                               CounterRng(9, "disturbances[0].linear_impulse_Ns", i).Uniform(2)};
    for (int k = 0; k < 4; ++k) {
      EXPECT_EQ(x[k], expected[k]) << "trial " << i << " component " << k;
      EXPECT_EQ(u[k], boost::math::quantile(kStandardNormal, expected[k])) << "trial " << i << " component " << k;
    }
  }
}

// Largest |ECDF - Phi| of one coordinate (Kolmogorov-Smirnov statistic).
double KolmogorovSmirnov(std::vector<double> u) {
  std::sort(u.begin(), u.end());
  const double n = static_cast<double>(u.size());
  double worst = 0;
  for (std::size_t i = 0; i < u.size(); ++i) {
    const double F = boost::math::cdf(kStandardNormal, u[i]);
    worst = std::max({worst, std::abs(F - i / n), std::abs((i + 1) / n - F)});
  }
  return worst;
}

// Random points pass the 1% KS test; Sobol' (N = 2^m) and LHS points, one per stratum of width 1/N,
// are within 1/N of Phi everywhere.
TEST(SamplingDesign, MarginalsAreStandardNormal) {
  constexpr int n = 4096, d = 6;
  for (const DesignKind kind : kAllDesigns) {
    const SamplingDesign design(kind, 3, Blocks(d), n);
    std::vector<std::vector<double>> columns(d, std::vector<double>(n));
    Eigen::VectorXd u;
    for (int i = 0; i < n; ++i) {
      design.Point(i, &u);
      for (int j = 0; j < d; ++j) columns[j][i] = u[j];
    }
    const double bound = kind == DesignKind::kRandom ? 1.63 / std::sqrt(n) : 1.0 / n + 1e-12;
    for (int j = 0; j < d; ++j) {
      const double ks = KolmogorovSmirnov(columns[j]);
      EXPECT_LT(ks, bound) << ToString(kind) << " dimension " << j;
      EXPECT_GT(ks, 0.1 / n) << ToString(kind) << " dimension " << j << ": suspiciously exact";
    }
  }
}

// Owen scrambling keeps the net: at N = 2^m each coordinate has one point in each [k/N, (k+1)/N),
// and the first two coordinates (a (0, m, 2)-net) one point in each box of area 1/N.
TEST(SamplingDesign, SobolPointsAreStratifiedAndANetInTheFirstTwoDimensions) {
  constexpr int m = 10, n = 1 << m, d = 12;
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    const SamplingDesign design(DesignKind::kSobol, seed, Blocks(d), n);
    std::vector<std::uint32_t> digits(static_cast<std::size_t>(n) * d);
    Eigen::VectorXd x;
    for (int i = 0; i < n; ++i) {
      design.UniformPoint(i, &x);
      for (int j = 0; j < d; ++j) {
        ASSERT_GT(x[j], 0.0);
        ASSERT_LT(x[j], 1.0);
        digits[i * d + j] = static_cast<std::uint32_t>(std::ldexp(x[j], 32));
      }
    }
    for (int j = 0; j < d; ++j) {
      std::vector<int> count(n, 0);
      for (int i = 0; i < n; ++i) ++count[digits[i * d + j] >> (32 - m)];
      EXPECT_EQ(*std::min_element(count.begin(), count.end()), 1) << "seed " << seed << " dimension " << j;
      EXPECT_EQ(*std::max_element(count.begin(), count.end()), 1) << "seed " << seed << " dimension " << j;
    }
    for (int a = 0; a <= m; ++a) {
      std::vector<int> count(n, 0);
      for (int i = 0; i < n; ++i) {
        const std::uint64_t x0 = digits[i * d], x1 = digits[i * d + 1];
        ++count[((x0 >> (32 - a)) << (m - a)) | (x1 >> (32 - (m - a)))];
      }
      EXPECT_EQ(*std::max_element(count.begin(), count.end()), 1) << "seed " << seed << " boxes 2^-" << a << " x 2^-" << m - a;
    }
  }
}

// Owen's nested scrambling applies the same flips to a shared prefix and keeps the first differing
// digit different, so the length of the common prefix of any two points is the unscrambled one.
// Trial i >= 1 is Boost's point i - 1 (Boost skips the origin), trial 0 the origin.
TEST(SamplingDesign, SobolIsBoostsSequenceUnderANestedScramble) {
  constexpr int n = 300, d = 9;
  const SamplingDesign design(DesignKind::kSobol, 5, Blocks(d), n);
  boost::random::sobol engine(d);
  std::vector<std::uint32_t> boost_digits(static_cast<std::size_t>(n) * d, 0), ours(static_cast<std::size_t>(n) * d);
  for (int i = 1; i < n; ++i)
    for (int j = 0; j < d; ++j) boost_digits[i * d + j] = static_cast<std::uint32_t>(engine() >> 32);
  Eigen::VectorXd x;
  int unchanged = 0;
  for (int i = 0; i < n; ++i) {
    design.UniformPoint(i, &x);
    for (int j = 0; j < d; ++j) {
      ours[i * d + j] = static_cast<std::uint32_t>(std::ldexp(x[j], 32));
      unchanged += ours[i * d + j] == boost_digits[i * d + j];
    }
  }
  EXPECT_LT(unchanged, 3) << "the scrambling leaves points as they were";
  int same_difference = 0, pairs = 0;
  for (int j = 0; j < d; ++j)
    for (int a = 0; a < n; ++a)
      for (int b = a + 1; b < n; ++b, ++pairs) {
        const std::uint32_t boost_xor = boost_digits[a * d + j] ^ boost_digits[b * d + j];
        const std::uint32_t our_xor = ours[a * d + j] ^ ours[b * d + j];
        ASSERT_EQ(std::countl_zero(our_xor), std::countl_zero(boost_xor)) << "dimension " << j << ", trials " << a << " and " << b;
        same_difference += our_xor == boost_xor;
      }
  // A digital shift (one XOR per dimension) would keep every difference; Owen's scrambling does not.
  EXPECT_LT(same_difference, pairs / 100) << "of " << pairs << " pairs";
}

TEST(SamplingDesign, LatinHypercubeHasOnePointPerStratum) {
  for (const int n : {1000, 1, 2, 1024, 4097}) {
    constexpr int d = 5;
    const SamplingDesign design(DesignKind::kLatinHypercube, 11, Blocks(d), n);
    std::vector<std::vector<int>> count(d, std::vector<int>(n, 0));
    Eigen::VectorXd x;
    for (int i = 0; i < n; ++i) {
      design.UniformPoint(i, &x);
      for (int j = 0; j < d; ++j) {
        ASSERT_GT(x[j], 0.0);
        ASSERT_LT(x[j], 1.0);
        ++count[j][static_cast<int>(std::floor(x[j] * n))];
      }
    }
    for (int j = 0; j < d; ++j)
      for (int k = 0; k < n; ++k) ASSERT_EQ(count[j][k], 1) << "trials " << n << " dimension " << j << " stratum " << k;
  }
  // Dimensions are permuted independently, not all alike.
  const SamplingDesign design(DesignKind::kLatinHypercube, 11, Blocks(3), 1000);
  Eigen::VectorXd x;
  int same = 0;
  for (int i = 0; i < 1000; ++i) {
    design.UniformPoint(i, &x);
    same += std::floor(x[0] * 1000) == std::floor(x[1] * 1000);
  }
  EXPECT_LT(same, 10);
}

TEST(SamplingDesign, HugeCampaignsNeedNoMemoryPerTrial) {
  constexpr std::int64_t n = 4000000000;
  constexpr int d = 30, points = 2000;
  for (const DesignKind kind : kAllDesigns) {
    const std::size_t before = mallinfo2().uordblks;
    const SamplingDesign design(kind, 17, Blocks(d), n);
    const std::size_t held = mallinfo2().uordblks - before;
    EXPECT_LT(held, 16384u) << ToString(kind) << ": " << held << " bytes";
    Eigen::VectorXd u(d);
    const auto start = std::chrono::steady_clock::now();
    for (int k = 0; k < points; ++k) {
      design.Point(n - 1 - k, &u);
      ASSERT_TRUE(u.allFinite()) << ToString(kind) << " trial " << n - 1 - k;
    }
    const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count() / points;
    std::printf("%s: %zu bytes held for %lld trials; Point for d = %d: %.2f us\n", ToString(kind), held,
                static_cast<long long>(n), d, us);
    EXPECT_LT(us, 1000.0) << ToString(kind);
  }
}

TEST(SamplingDesign, NamesRoundTripAndBadInputIsRejected) {
  for (const DesignKind kind : kAllDesigns) EXPECT_EQ(DesignFromName(ToString(kind)), kind);
  EXPECT_THROW(DesignFromName("halton"), std::invalid_argument);
  EXPECT_THROW(DesignFromName("Sobol"), std::invalid_argument);
  try {
    SamplingDesign(DesignKind::kSobol, 1, {{"a", 3000}, {"b", 668}}, 10);
    ADD_FAILURE() << "3668 Sobol' dimensions accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("3668"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("3667"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(SamplingDesign(DesignKind::kSobol, 1, {{"a", 3667}}, 10));
  EXPECT_NO_THROW(SamplingDesign(DesignKind::kRandom, 1, {{"a", 5000}}, 10));
  EXPECT_THROW(SamplingDesign(DesignKind::kSobol, 1, Blocks(3), (std::int64_t{1} << 32) + 1), std::invalid_argument);
  EXPECT_THROW(SamplingDesign(DesignKind::kLatinHypercube, 1, Blocks(3), 0), std::invalid_argument);
  EXPECT_THROW(SamplingDesign(DesignKind::kRandom, 1, {{"a", -1}}, 10), std::invalid_argument);
  const SamplingDesign design(DesignKind::kSobol, 1, Blocks(3), 10);
  Eigen::VectorXd u;
  EXPECT_THROW(design.Point(10, &u), std::out_of_range);
  EXPECT_THROW(design.Point(-1, &u), std::out_of_range);
}

}  // namespace
}  // namespace dasr
