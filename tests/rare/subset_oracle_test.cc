// dasr's subset simulation side by side with OpenTURNS's SubsetSampling (the field's maintained
// implementation; its limit states written as OT::SymbolicFunction formulas, so nothing is shared
// with dasr's) at the same budget on the same problems: over repeated runs, the two mean estimates
// agree within their standard errors, and both lie near the truth.
#include <gtest/gtest.h>
#include <openturns/OT.hxx>

#include <cmath>
#include <cstdio>
#include <string>

#include "rare/analytic_limit_states.h"
#include "rare/subset_simulation.h"

namespace dasr {
namespace {

struct Runs {
  double mean = 0.0, sd_of_mean = 0.0, observed_cov = 0.0, stated_cov = 0.0, evaluations = 0.0;
};

Runs Summarise(const std::vector<double>& p, const std::vector<double>& cov, const std::vector<double>& evaluations) {
  Runs r;
  const double n = static_cast<double>(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    r.mean += p[i] / n;
    r.stated_cov += cov[i] / n;
    r.evaluations += evaluations[i] / n;
  }
  double ss = 0.0;
  for (const double x : p) ss += (x - r.mean) * (x - r.mean);
  const double sd = std::sqrt(ss / (n - 1));
  r.sd_of_mean = sd / std::sqrt(n);
  r.observed_cov = sd / r.mean;
  return r;
}

Runs OpenTurnsRuns(const std::string& formula, int d, int n, int runs) {
  OT::Description inputs(d);
  for (int j = 0; j < d; ++j) inputs[j] = "x" + std::to_string(j);
  std::vector<double> p, cov, evaluations;
  for (int run = 1; run <= runs; ++run) {
    OT::RandomGenerator::SetSeed(run);
    const OT::SymbolicFunction g(inputs, OT::Description(1, formula));
    const OT::Normal normal(d);
    const OT::RandomVector x(normal);
    const OT::CompositeRandomVector y(g, x);
    OT::SubsetSampling algorithm(OT::ThresholdEvent(y, OT::Less(), 0.0));
    algorithm.setMaximumOuterSampling(n);
    algorithm.setConditionalProbability(0.1);
    algorithm.run();
    const OT::ProbabilitySimulationResult result = algorithm.getResult();
    p.push_back(result.getProbabilityEstimate());
    cov.push_back(result.getCoefficientOfVariation());
    evaluations.push_back(static_cast<double>(g.getEvaluationCallsNumber()));
  }
  return Summarise(p, cov, evaluations);
}

Runs DasrRuns(const LimitState& problem, int n, int runs) {
  std::vector<double> p, cov, evaluations;
  for (int run = 1; run <= runs; ++run) {
    SubsetOptions options;
    options.samples_per_level = n;
    options.seed = static_cast<std::uint64_t>(run);
    const SubsetSummary s = RunSubsetSimulation(problem.dimension, options, Evaluator(problem));
    p.push_back(s.probability);
    cov.push_back(s.cov);
    evaluations.push_back(static_cast<double>(s.evaluations));
  }
  return Summarise(p, cov, evaluations);
}

void Compare(const LimitState& problem, const std::string& formula, int n, int runs) {
  const Runs ours = DasrRuns(problem, n, runs), theirs = OpenTurnsRuns(formula, problem.dimension, n, runs);
  for (const auto& [who, r] : {std::pair{"dasr", ours}, std::pair{"OpenTURNS", theirs}}) {
    std::printf("%-12s %-10s N=%d: mean/p=%.3f (+- %.3f)  cov observed %.3f stated %.3f  evaluations %.0f\n", problem.name.c_str(), who, n,
                r.mean / problem.probability, r.sd_of_mean / problem.probability, r.observed_cov, r.stated_cov, r.evaluations);
  }
  const double joint = std::hypot(ours.sd_of_mean, theirs.sd_of_mean);
  EXPECT_NEAR(ours.mean, theirs.mean, 4.0 * joint) << problem.name;
  EXPECT_NEAR(ours.mean / problem.probability, 1.0, 0.15) << problem.name;
  EXPECT_NEAR(theirs.mean / problem.probability, 1.0, 0.15) << problem.name;
}

std::string SumFormula(int d, double beta) {
  std::string sum;
  for (int j = 0; j < d; ++j) sum += (j ? "+x" : "x") + std::to_string(j);
  return std::to_string(beta) + "-(" + sum + ")/sqrt(" + std::to_string(d) + ")";
}

TEST(SubsetOracle, LinearAgreesWithOpenTurns) {
  for (const int d : {2, 10}) Compare(LinearLimitState(d, 4.7534), SumFormula(d, 4.7534), 1500, 30);
}

TEST(SubsetOracle, ParabolicAndFourBranchAgreeWithOpenTurns) {
  Compare(ParabolicLimitState(), "5-0.2*(x0-x1)^2-(x0+x1)/sqrt(2)", 1000, 30);
  Compare(FourBranchLimitState(),
          "min(min(3+0.1*(x0-x1)^2-(x0+x1)/sqrt(2),3+0.1*(x0-x1)^2+(x0+x1)/sqrt(2)),min((x0-x1)+7/sqrt(2),(x1-x0)+7/sqrt(2)))",
          1000, 30);
}

}  // namespace
}  // namespace dasr
