// Rate identification over the decay windows trials find (scenario/decay_window.h), against the
// loop's rate: the zero-order-hold rate -ln(1 - k h) / h of the chosen gain. S2 and its variants for
// the base after a knock; subsets of the shipped paper_disturbance and paper_singularity campaigns
// for the line k_hat = alpha k + beta that `dasr fit` reports.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "analysis/campaign_rates.h"
#include "analysis/early_stop.h"
#include "analysis/rate_fit.h"
#include "campaign/campaign.h"
#include "campaign/ledger.h"
#include "campaign/metrics.h"
#include "campaign/run_campaign.h"
#include "scenario/run_scenario.h"
#include "scenario/scenario_file.h"
#include "support/program.h"

namespace dasr::analysis {
namespace {

#ifdef DASR_SANITIZED
// A 20-s trial is about 30 times slower under the sanitizers: three trials, the fewest alpha with
// one gain is computed from; the rank-correlation check needs the ordinary suite's forty.
constexpr int kCampaignTrials = 3;
#else
constexpr int kCampaignTrials = 40;
#endif

// S2 with the base gain k_0 and the momentum filter's time constant tau [s].
ScenarioResult RunS2(double k0, double tau) {
  Scenario s2 = LoadScenario("S2");
  s2.planner.k_0.setConstant(k0);
  s2.momentum_filter_time_constant = tau;
  return RunScenario(s2, RunOptions{});
}

TEST(RateWindows, S2BaseRatesAreTheLoopsAfterTheKnockForEveryGainAndFilter) {
  struct Case {
    double k0, tau;
  };
  for (const Case c : {Case{2.0, 0.2}, Case{1.0, 0.2}, Case{3.0, 0.2}}) {
    const ScenarioResult r = RunS2(c.k0, c.tau);
    ASSERT_EQ(r.outcome, RunOutcome::kCompleted) << r.message;
    const ScenarioMetrics& m = r.metrics;
    const double loop = RealisedRate(c.k0, 0.001);
    std::printf("measured: S2 k_0 = %g, tau = %g: base position %.5f /s over [%.3f, %.3f] s (%s), attitude %.5f /s over "
                "[%.3f, %.3f] s (%s); loop %.5f /s\n",
                c.k0, c.tau, m.rate_base_position_per_s, m.rate_base_position_window_interval_s.value_or(std::make_pair(NAN, NAN)).first,
                m.rate_base_position_window_interval_s.value_or(std::make_pair(NAN, NAN)).second, m.rate_base_position_window.c_str(),
                m.rate_base_attitude_per_s, m.rate_base_attitude_window_interval_s.value_or(std::make_pair(NAN, NAN)).first,
                m.rate_base_attitude_window_interval_s.value_or(std::make_pair(NAN, NAN)).second, m.rate_base_attitude_window.c_str(), loop);
    EXPECT_NEAR(m.rate_base_position_per_s, loop, 0.02 * loop) << "k_0 = " << c.k0 << ", tau = " << c.tau;
    EXPECT_NEAR(m.rate_base_attitude_per_s, loop, 0.02 * loop) << "k_0 = " << c.k0 << ", tau = " << c.tau;
    ASSERT_TRUE(m.rate_base_position_window_interval_s.has_value());
    EXPECT_GE(m.rate_base_position_window_interval_s->first, 6.05 + 8 * c.tau);  // past the pulse and the filter's transient
  }
}

TEST(RateWindows, S2WithoutAMomentumFilterTheKnockBarelyMovesTheBaseAndItsHoldingFloorEndsTheWindow) {
  // With tau = 0 the planner's momentum lags one period: the knock moves the base by 0.6 um (not
  // 0.14 mm), which decays at k_0 until the base's holding floor (about 0.1 um, growing as the
  // balance arm extends to follow the drifting centre of mass, ERRATA P1) shows at about 6.5 s. The
  // attitude rate is the loop's; the position rate comes out 6% high (2.13 /s), because the floor's
  // drift runs against the error: a known limit of one exponential on this channel, written in
  // the README.
  const ScenarioResult r = RunS2(2.0, 0.0);
  const ScenarioMetrics& m = r.metrics;
  const double loop = RealisedRate(2.0, 0.001);
  std::printf("measured: S2 tau = 0: base position %.5f /s over [%.3f, %.3f] s (%s), attitude %.5f /s (%s); loop %.5f /s\n",
              m.rate_base_position_per_s, m.rate_base_position_window_interval_s.value_or(std::make_pair(NAN, NAN)).first,
              m.rate_base_position_window_interval_s.value_or(std::make_pair(NAN, NAN)).second,
              m.rate_base_position_window.c_str(), m.rate_base_attitude_per_s, m.rate_base_attitude_window.c_str(), loop);
  EXPECT_LT(m.max_base_position_error_m, 1e-2);
  EXPECT_NEAR(m.rate_base_attitude_per_s, loop, 0.02 * loop);
  ASSERT_TRUE(m.rate_base_position_window_interval_s.has_value());
  EXPECT_EQ(m.rate_base_position_window, "departure");
  EXPECT_LT(m.rate_base_position_window_interval_s->second, 6.6);
  EXPECT_GT(m.rate_base_position_per_s, loop);  // the floor's drift shortens the decay, as explained above
}

TEST(RateWindows, WithoutAKnockTheBaseHasNoWindowAndSaysSo) {
  const ScenarioResult r = RunScenario(LoadScenario("S1"), RunOptions{});
  EXPECT_TRUE(std::isnan(r.metrics.rate_base_position_per_s));
  EXPECT_EQ(r.metrics.rate_base_position_window, "no_event");
  EXPECT_FALSE(r.metrics.rate_base_position_window_interval_s.has_value());
  // The end effector's window opens once the path is at rest.
  ASSERT_TRUE(r.metrics.rate_ee_position_window_interval_s.has_value());
  EXPECT_GE(r.metrics.rate_ee_position_window_interval_s->first, 10.0);
}

// The first kCampaignTrials trials of a shipped campaign, run into a fresh folder, and their rates.
std::vector<ChannelRates> CampaignRates(const std::string& name) {
  Campaign c = LoadCampaign(name);
  c.trials = kCampaignTrials;
  CampaignRunOptions options;
  options.out_dir = testing::TempDir("rate_windows_" + name).string();
  options.progress = false;
  options.threads = 2;
  options.stop_rule = MakeEarlyStopRule;
  RunCampaign(c, options);
  const Ledger ledger(options.out_dir);
  return IdentifyCampaignRates(ledger, ledger.Rows(), c, 0.95);
}

// alpha of a channel: the line's slope, or mean k_hat / k with one gain.
double Alpha(const ChannelRates& c) { return c.kind == ChannelRates::Kind::kLine ? c.fit.alpha : c.ratio; }

TEST(RateWindows, PaperDisturbanceBaseRatesAreTheGainsAndFollowNoPulseTiming) {
  const std::vector<ChannelRates> channels = CampaignRates("paper_disturbance");
  for (const ChannelRates& c : channels) {
    if (c.channel.rfind("base", 0) != 0) continue;
    ASSERT_NE(c.kind, ChannelRates::Kind::kNoWindows) << c.channel;
    std::printf("measured: paper_disturbance (%d trials) %s: alpha %.4f, %d windows\n", kCampaignTrials, c.channel.c_str(),
                Alpha(c), c.windows);
    for (const auto& [reason, count] : c.no_window) std::printf("measured:   no window in %d trials: %s\n", count, reason.c_str());
    EXPECT_GE(c.windows, 0.9 * kCampaignTrials) << c.channel;
    EXPECT_NEAR(Alpha(c), 1.0, 0.03) << c.channel;
    EXPECT_FALSE(c.unrelated.empty()) << c.channel;  // the campaign disperses the pulse's start and duration
    for (const auto& [input, rho] : c.unrelated) {
      std::printf("measured:   Spearman with %s %+.3f\n", input.c_str(), rho);
#ifndef DASR_SANITIZED
      EXPECT_LT(std::abs(rho), 0.5) << c.channel << " against " << input;
#endif
    }
  }
}

TEST(RateWindows, PaperSingularityEndEffectorRatesAreTheGains) {
  const std::vector<ChannelRates> channels = CampaignRates("paper_singularity");
  for (const ChannelRates& c : channels) {
    if (c.channel.rfind("end-effector", 0) != 0) continue;
    ASSERT_NE(c.kind, ChannelRates::Kind::kNoWindows) << c.channel;
    std::printf("measured: paper_singularity (%d trials) %s: alpha %.4f, %d windows, %d series fits\n", kCampaignTrials,
                c.channel.c_str(), Alpha(c), c.windows, c.from_series);
    EXPECT_NEAR(Alpha(c), 1.0, 0.01) << c.channel;
  }
}

TEST(RateWindows, ARateThatFollowsAPulsesTimingIsFlagged) {
  // Rows whose base rate grows with the pulse's start, as the old fixed window's did with its
  // duration: the correlation IdentifyCampaignRates reports is +1 (dasr fit warns above 0.8); a
  // pulse duration that does not vary has none.
  Campaign c = LoadCampaign("paper_disturbance");
  c.trials = 10;
  const std::string dir = testing::TempDir("rate_windows_flagged").string();
  Ledger ledger(dir, c, /*fresh=*/true);
  for (int i = 0; i < c.trials; ++i) {
    Ledger::Row row{i, "pass", "", "", "[]", std::vector<double>(NumericMetrics().size(), NAN),
                    std::vector<std::string>(TextMetrics().size(), "departure"), "[]"};
    row.inputs = "{\"disturbances[0].start_s\": " + std::to_string(5.0 + 0.1 * i) + ", \"disturbances[0].duration_s\": 0.05}";
    row.metrics[MetricIndex("rate_base_position_per_s")] = 1.5 + 0.1 * i;
    row.metrics[MetricIndex("rate_base_position_window_start_s")] = 7.0;
    row.metrics[MetricIndex("rate_base_position_window_end_s")] = 9.0;
    ledger.InsertRow(row);
  }
  const std::vector<ChannelRates> channels = IdentifyCampaignRates(ledger, ledger.Rows(), c, 0.9);
  const ChannelRates& base = channels[2];
  ASSERT_EQ(base.channel, "base position");
  EXPECT_EQ(base.windows, c.trials);
  ASSERT_EQ(base.unrelated.size(), 1u);
  EXPECT_EQ(base.unrelated[0].first, "disturbances[0].start_s");
  EXPECT_DOUBLE_EQ(base.unrelated[0].second, 1.0);
  EXPECT_EQ(channels[3].no_window.at("departure"), c.trials);  // no attitude window in these rows
}

}  // namespace
}  // namespace dasr::analysis
