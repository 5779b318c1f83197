// The search engine on analytic functions of z in [0, 1]^d whose minimum is known, its points
// against pagmo driven directly (one fitness call at a time, no announcing copy), the budget, the
// stop at the first violation and a search resumed from the values of an interrupted one.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/cmaes.hpp>
#include <pagmo/algorithms/de.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>
#include <vector>

#include "search/falsification.h"

namespace dasr {
namespace {

using Function = std::function<double(const Eigen::VectorXd&)>;

// f(z) = sum (z_j - c_j)^2, c_j = 0.3 + 0.1 j: the minimum 0 at c.
double Quadratic(const Eigen::VectorXd& z) {
  double f = 0.0;
  for (Eigen::Index j = 0; j < z.size(); ++j) f += std::pow(z[j] - (0.3 + 0.1 * static_cast<double>(j)), 2);
  return f;
}
Eigen::VectorXd QuadraticMinimum(int d) {
  Eigen::VectorXd c(d);
  for (int j = 0; j < d; ++j) c[j] = 0.3 + 0.1 * j;
  return c;
}

// Rosenbrock's valley in x = 4 z - 2 in [-2, 2]^d: the minimum 0 at x = 1, z = 0.75.
double Rosenbrock(const Eigen::VectorXd& z) {
  const Eigen::VectorXd x = 4.0 * z.array() - 2.0;
  double f = 0.0;
  for (Eigen::Index j = 0; j + 1 < x.size(); ++j) f += 100.0 * std::pow(x[j + 1] - x[j] * x[j], 2) + std::pow(1.0 - x[j], 2);
  return f;
}

// Every point a search asks for, in order, and the search's summary.
struct Trace {
  std::vector<SearchPoint> points;
  SearchSummary summary;
};

Trace Search(int d, const FalsifyOptions& o, const Function& f) {
  Trace t;
  t.summary = RunFalsification(d, o, [&](const std::vector<SearchPoint>& batch) {
    std::vector<double> g;
    for (const SearchPoint& p : batch) {
      EXPECT_EQ(p.index, static_cast<std::int64_t>(t.points.size()));
      t.points.push_back(p);
      g.push_back(f(p.z));
    }
    return g;
  });
  return t;
}

FalsifyOptions Options(FalsifyOptions::Method method, std::int64_t budget) {
  FalsifyOptions o;
  o.method = method;
  o.budget = budget;
  o.stop_at_violation = false;
  o.seed = 7;
  return o;
}

void ExpectMinimumFound(const Trace& t, const Eigen::VectorXd& minimum, const char* what) {
  ASSERT_GE(t.summary.best_index, 0);
  const Eigen::VectorXd& z = t.points[static_cast<std::size_t>(t.summary.best_index)].z;
  const double error = (z - minimum).cwiseAbs().maxCoeff();
  std::size_t reached = 0;  // the first evaluation within 1e-6 of the minimum
  while (reached < t.points.size() && (t.points[reached].z - minimum).cwiseAbs().maxCoeff() > 1e-6) ++reached;
  std::printf("measured: %s: |z - z*|_inf = %.3g, f = %.3g after %lld evaluations; within 1e-6 from evaluation %zu\n", what, error,
              t.summary.best, static_cast<long long>(t.summary.evaluations), reached + 1);
  EXPECT_LE(error, 1e-6) << what;
}

TEST(Falsification, CmaesReachesAQuadraticsMinimum) {
  const Trace t = Search(5, Options(FalsifyOptions::Method::kCmaes, 2000), Quadratic);
  EXPECT_EQ(t.summary.status, "budget");
  EXPECT_EQ(t.summary.evaluations, 2000);
  ExpectMinimumFound(t, QuadraticMinimum(5), "cmaes, quadratic in 5-D, 2000 evaluations");
}

TEST(Falsification, CmaesReachesTheBottomOfRosenbrocksValley) {
  const Trace t = Search(4, Options(FalsifyOptions::Method::kCmaes, 6000), Rosenbrock);
  ExpectMinimumFound(t, Eigen::VectorXd::Constant(4, 0.75), "cmaes, Rosenbrock in 4-D, 6000 evaluations");
}

TEST(Falsification, DifferentialEvolutionReachesAQuadraticsMinimum) {
  FalsifyOptions o = Options(FalsifyOptions::Method::kDe, 6000);
  o.population = 20;
  const Trace t = Search(5, o, Quadratic);
  ExpectMinimumFound(t, QuadraticMinimum(5), "de, quadratic in 5-D, 6000 evaluations");
}

// The announcing copy changes nothing: pagmo itself, evolving one generation per call with a problem
// that computes each fitness when asked, asks for the same points in the same order.
struct Direct {
  std::vector<std::vector<double>>* asked;
  int d;
  pagmo::vector_double fitness(const pagmo::vector_double& z) const {
    asked->push_back(z);
    return {Quadratic(Eigen::Map<const Eigen::VectorXd>(z.data(), d))};
  }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    return {pagmo::vector_double(static_cast<std::size_t>(d), 0.0), pagmo::vector_double(static_cast<std::size_t>(d), 1.0)};
  }
};

TEST(Falsification, AsksForThePointsPagmoAsksForWhenDrivenDirectly) {
  for (const auto method : {FalsifyOptions::Method::kCmaes, FalsifyOptions::Method::kDe}) {
    const int d = 3, generations = 12;
    FalsifyOptions o = Options(method, 0);
    const int lambda = FalsifyOptions::PopulationFor(d);
    o.budget = static_cast<std::int64_t>(lambda) * (generations + 1);
    const Trace t = Search(d, o, Quadratic);
    ASSERT_EQ(t.points.size(), static_cast<std::size_t>(o.budget));

    std::vector<std::vector<double>> asked;
    pagmo::population pop{Direct{&asked, d}};
    for (int i = 0; i < lambda; ++i) {
      const Eigen::VectorXd& z = t.points[static_cast<std::size_t>(i)].z;  // generation 0, as the search drew it
      pop.push_back(std::vector<double>(z.data(), z.data() + d), {Quadratic(z)});
    }
    const unsigned seed = static_cast<unsigned>(o.seed);
    pagmo::algorithm algo = method == FalsifyOptions::Method::kCmaes
                                ? pagmo::algorithm{pagmo::cmaes(1, -1, -1, -1, -1, o.sigma0, 0.0, 0.0, true, true, seed)}
                                : pagmo::algorithm{pagmo::de(1, 0.8, 0.9, 2, 0.0, 0.0, seed)};
    for (int g = 0; g < generations; ++g) pop = algo.evolve(pop);
    ASSERT_EQ(asked.size(), static_cast<std::size_t>(lambda * generations)) << ToString(method);
    for (std::size_t i = 0; i < asked.size(); ++i) {
      const SearchPoint& p = t.points[static_cast<std::size_t>(lambda) + i];
      EXPECT_EQ(p.generation, 1 + static_cast<int>(i) / lambda);
      EXPECT_EQ(p.individual, static_cast<int>(i) % lambda);
      ASSERT_EQ(std::vector<double>(p.z.data(), p.z.data() + d), asked[i]) << ToString(method) << " point " << p.index;
    }
  }
}

TEST(Falsification, StopsAfterTheGenerationOfTheFirstViolationAndCutsTheLastToTheBudget) {
  FalsifyOptions o = Options(FalsifyOptions::Method::kCmaes, 10000);
  o.stop_at_violation = true;
  o.population = 10;
  const Trace t = Search(5, o, [](const Eigen::VectorXd& z) { return Quadratic(z) - 1e-3; });
  EXPECT_EQ(t.summary.status, "violated");
  ASSERT_GE(t.summary.first_violation, 0);
  EXPECT_LE(t.points[static_cast<std::size_t>(t.summary.first_violation)].z.size(), 5);
  EXPECT_LE(Quadratic(t.points[static_cast<std::size_t>(t.summary.first_violation)].z), 1e-3);
  for (std::int64_t i = 0; i < t.summary.first_violation; ++i) EXPECT_GT(Quadratic(t.points[static_cast<std::size_t>(i)].z), 1e-3);
  EXPECT_EQ(t.summary.evaluations % 10, 0);  // the whole generation it was found in
  EXPECT_EQ(t.summary.evaluations / 10, t.summary.first_violation / 10 + 1);
  std::printf("measured: first violation of |z - c|^2 < 1e-3 in 5-D at evaluation %lld\n", static_cast<long long>(t.summary.first_violation + 1));

  o.budget = 47;
  const Trace cut = Search(5, o, Quadratic);
  EXPECT_EQ(cut.summary.status, "budget");
  EXPECT_EQ(cut.summary.evaluations, 47);
  ASSERT_EQ(cut.summary.generations.size(), 5u);
  EXPECT_EQ(cut.summary.generations.back().evaluations, 7);
}

TEST(Falsification, RandomSamplingLeavesThePointsToTheCaller) {
  FalsifyOptions o = Options(FalsifyOptions::Method::kRandom, 20);
  o.population = 8;
  int calls = 0;
  const SearchSummary s = RunFalsification(4, o, [&](const std::vector<SearchPoint>& batch) {
    ++calls;
    std::vector<double> g;
    for (const SearchPoint& p : batch) {
      EXPECT_EQ(p.z.size(), 0);
      g.push_back(static_cast<double>(100 - p.index));
    }
    return g;
  });
  EXPECT_EQ(calls, 3);
  EXPECT_EQ(s.evaluations, 20);
  EXPECT_EQ(s.best_index, 19);
  EXPECT_EQ(s.best, 81.0);
}

// An evaluator that stops short leaves the search incomplete; run again with the values it had and
// the rest computed, the search asks for exactly the points an uninterrupted one asks for.
TEST(Falsification, AnInterruptedSearchResumesToThePointsOfAnUninterruptedOne) {
  const FalsifyOptions o = Options(FalsifyOptions::Method::kCmaes, 300);
  const Trace whole = Search(5, o, Rosenbrock);
  std::vector<double> kept;
  const SearchSummary cut = RunFalsification(5, o, [&](const std::vector<SearchPoint>& batch) {
    std::vector<double> g;
    for (const SearchPoint& p : batch) {
      if (p.index == 123) return g;  // killed here
      g.push_back(Rosenbrock(p.z));
      kept.push_back(g.back());
    }
    return g;
  });
  EXPECT_EQ(cut.status, "incomplete");
  ASSERT_EQ(kept.size(), 123u);
  std::int64_t n = 0;
  const SearchSummary resumed = RunFalsification(5, o, [&](const std::vector<SearchPoint>& batch) {
    std::vector<double> g;
    for (const SearchPoint& p : batch) {
      EXPECT_EQ(std::vector<double>(p.z.data(), p.z.data() + 5), std::vector<double>(whole.points[n].z.data(), whole.points[n].z.data() + 5));
      g.push_back(p.index < 123 ? kept[static_cast<std::size_t>(p.index)] : Rosenbrock(p.z));
      ++n;
    }
    return g;
  });
  EXPECT_EQ(n, 300);
  EXPECT_EQ(resumed.best_index, whole.summary.best_index);
  EXPECT_EQ(resumed.best, whole.summary.best);
}

}  // namespace
}  // namespace dasr
