// Sobol' indices (issue 17): the pick-freeze design's layout, the Saltelli and Jansen estimators on the
// Ishigami function against its closed-form indices and against OpenTURNS's own estimators on its own
// design, and the indices of a campaign with design = "saltelli".
#include "analysis/sobol_indices.h"

#include <gtest/gtest.h>
#include <openturns/OT.hxx>

#include <cmath>
#include <filesystem>
#include <numbers>

#include "campaign/campaign.h"
#include "campaign/run_campaign.h"
#include "campaign/sampling_design.h"
#include "support/program.h"

namespace dasr::analysis {
namespace {

constexpr double kPi = std::numbers::pi;

double Ishigami(double x1, double x2, double x3) { return std::sin(x1) + 7.0 * std::pow(std::sin(x2), 2) + 0.1 * std::pow(x3, 4) * std::sin(x1); }

// The Ishigami function's indices (a = 7, b = 0.1) in closed form: first S1, S2, S3, then total.
struct Truth {
  double first[3], total[3];
};
Truth IshigamiTruth() {
  const double a = 7.0, b = 0.1, pi4 = std::pow(kPi, 4), pi8 = pi4 * pi4;
  const double v1 = 0.5 * std::pow(1.0 + b * pi4 / 5.0, 2), v2 = a * a / 8.0, v13 = 8.0 * b * b * pi8 / 225.0;
  const double v = v1 + v2 + v13;
  return {{v1 / v, v2 / v, 0.0}, {(v1 + v13) / v, v2 / v, v13 / v}};
}

TEST(SobolIndices, TheSaltelliDesignIsAAndBAndAWithOneInputFromB) {
  const SamplingDesign d(DesignKind::kSaltelli, 5, {{"x", 2}, {"y", 1}, {"z", 3}}, 5 * 16);
  ASSERT_EQ(d.saltelli_rows(), 16);
  EXPECT_THROW(SamplingDesign(DesignKind::kSaltelli, 5, {{"x", 2}, {"y", 1}}, 10), std::invalid_argument);  // not 4 N
  for (std::int64_t k = 0; k < 16; ++k) {
    Eigen::VectorXd a, b, ab;
    d.UniformPoint(k, &a);
    d.UniformPoint(16 + k, &b);
    EXPECT_GT((a - b).cwiseAbs().minCoeff(), 0.0);
    const int offset[3] = {0, 2, 3}, size[3] = {2, 1, 3};
    for (int j = 0; j < 3; ++j) {
      d.UniformPoint((j + 2) * 16 + k, &ab);
      Eigen::VectorXd expected = a;
      expected.segment(offset[j], size[j]) = b.segment(offset[j], size[j]);
      EXPECT_EQ(ab, expected) << "matrix " << j + 2 << " row " << k;
    }
  }
}

TEST(SobolIndices, IshigamiAgreesWithTheClosedFormAndWithOpenTurns) {
  const Truth truth = IshigamiTruth();
  const std::int64_t n = 8192;
  const SamplingDesign design(DesignKind::kSaltelli, 1, {{"x1", 1}, {"x2", 1}, {"x3", 1}}, 5 * n);
  std::vector<double> f_a, f_b;
  std::vector<std::vector<double>> f_ab(3);
  Eigen::VectorXd x;
  const auto f = [&](std::int64_t trial) {
    design.UniformPoint(trial, &x);
    return Ishigami(kPi * (2 * x[0] - 1), kPi * (2 * x[1] - 1), kPi * (2 * x[2] - 1));
  };
  for (std::int64_t k = 0; k < n; ++k) {
    f_a.push_back(f(k));
    f_b.push_back(f(n + k));
    for (int j = 0; j < 3; ++j) f_ab[static_cast<std::size_t>(j)].push_back(f((j + 2) * n + k));
  }
  const SobolIndices ours = EstimateSobolIndices(f_a, f_b, f_ab, {"x1", "x2", "x3"}, 0.95, 500, 3);
  ASSERT_TRUE(ours.undefined.empty());

  OT::RandomGenerator::SetSeed(1);
  const OT::ComposedDistribution inputs(OT::Collection<OT::Distribution>(3, OT::Uniform(-kPi, kPi)));
  const OT::SymbolicFunction model(OT::Description({"x1", "x2", "x3"}), OT::Description(1, "sin(x1)+7*sin(x2)^2+0.1*x3^4*sin(x1)"));
  const OT::SobolIndicesExperiment experiment(inputs, n);
  const OT::Sample input = experiment.generate();
  const OT::Sample output = model(input);
  const OT::SaltelliSensitivityAlgorithm saltelli(input, output, n);
  const OT::JansenSensitivityAlgorithm jansen(input, output, n);
  const OT::Point ot_first = saltelli.getFirstOrderIndices(), ot_total = jansen.getTotalOrderIndices();

  int covered = 0;
  for (int j = 0; j < 3; ++j) {
    const SobolIndex& s = ours.inputs[static_cast<std::size_t>(j)];
    std::printf("x%d: first %.4f [%.4f, %.4f] (OpenTURNS %.4f, exact %.4f)  total %.4f [%.4f, %.4f] (OpenTURNS %.4f, exact %.4f)\n", j + 1,
                s.first, s.first_lower, s.first_upper, ot_first[j], truth.first[j], s.total, s.total_lower, s.total_upper, ot_total[j],
                truth.total[j]);
    EXPECT_NEAR(s.first, truth.first[j], 0.03) << "x" << j + 1;
    EXPECT_NEAR(s.total, truth.total[j], 0.03) << "x" << j + 1;
    EXPECT_NEAR(ot_first[j], truth.first[j], 0.05) << "x" << j + 1;
    EXPECT_NEAR(ot_total[j], truth.total[j], 0.05) << "x" << j + 1;
    EXPECT_NEAR(s.first, ot_first[j], 0.05) << "x" << j + 1;
    EXPECT_NEAR(s.total, ot_total[j], 0.05) << "x" << j + 1;
    covered += (s.first_lower <= truth.first[j] && truth.first[j] <= s.first_upper) +
               (s.total_lower <= truth.total[j] && truth.total[j] <= s.total_upper);
  }
  EXPECT_GE(covered, 5) << "of the six 95% bootstrap intervals";
}

TEST(SobolIndices, AreUndefinedForANonFiniteValueOrNoVariation) {
  const std::vector<double> a = {1, 2, 3}, b = {2, 3, 4};
  EXPECT_FALSE(EstimateSobolIndices(a, b, {{1, 2, -INFINITY}}, {"x"}, 0.9).undefined.empty());
  EXPECT_FALSE(EstimateSobolIndices({1, 1, 1}, {1, 1, 1}, {{1, 1, 1}}, {"x"}, 0.9).undefined.empty());
  EXPECT_TRUE(EstimateSobolIndices(a, b, {{1, 3, 3}}, {"x"}, 0.9).undefined.empty());
}

TEST(SobolIndices, OfACampaignNameTheGainThatDrivesTheErrorAtTheEnd) {
  // default_short's five inputs over half a second of S1 on the pick-freeze design: 64 rows per matrix.
  const Campaign c = LoadCampaign(testing::TestCampaign("saltelli_small"));
  CampaignRunOptions options;
  options.out_dir = testing::TempDir("sobol_campaign").string();
  options.threads = 2;
  options.progress = false;
  RunCampaign(c, options);
  const Ledger ledger(options.out_dir);
  const std::vector<SobolIndices> all = CampaignSobolIndices(c, ledger.Rows(), 0.9);
  ASSERT_EQ(all.size(), c.requirements.size());
  const SobolIndices& position = all[0];  // final_position_error_m < 1e-6
  ASSERT_TRUE(position.undefined.empty()) << position.undefined;
  const auto top = std::max_element(position.inputs.begin(), position.inputs.end(),
                                    [](const SobolIndex& x, const SobolIndex& y) { return x.total < y.total; });
  EXPECT_EQ(top->input, "planner.k_e_per_s");  // the error at the end decays at k_e: it alone sets it
  EXPECT_GT(top->first, 0.9);
  for (const SobolIndex& s : position.inputs) std::printf("%s: first %.3f, total %.3f\n", s.input.c_str(), s.first, s.total);
  // dasr stats prints them beside the rank correlations, and in its JSON.
  const testing::Result text = testing::Dasr("stats " + options.out_dir);
  EXPECT_NE(text.output.find("Sobol' indices of each input on each requirement's margin"), std::string::npos) << text.output;
  EXPECT_NE(text.output.find("    planner.k_e_per_s                        first "), std::string::npos) << text.output;
  EXPECT_NE(testing::Dasr("stats " + options.out_dir + " --json").output.find("\"sobol_indices\""), std::string::npos);
  // And the report, in its section on what drives the margins.
  ASSERT_EQ(testing::Dasr("report " + options.out_dir).exit_code, 0);
  const std::string report = testing::ReadAll(std::filesystem::path(options.out_dir) / "report" / "report.md");
  EXPECT_NE(report.find("### Sobol' indices"), std::string::npos) << report;
  EXPECT_NE(report.find("| final\\_position\\_error\\_m \\< 1e-6 | planner.k\\_e\\_per\\_s | 0.9"), std::string::npos) << report;
}

}  // namespace
}  // namespace dasr::analysis
