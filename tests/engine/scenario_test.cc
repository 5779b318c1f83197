// The paper's claims and the plant's physics on the shipped scenarios (issue 3, item 7).
#include "scenario/run_scenario.h"

#include <gtest/gtest.h>
#include <gmock/gmock.h>

#include <Eigen/SVD>
#include <algorithm>

#include <cmath>
#include <cstdio>
#include <cstring>

#include "campaign/metrics.h"
#include "common/builtin_files.h"
#include "planner/planner.h"
#include "robot/kinematics.h"
#include "scenario/scenario_file.h"
#include "scenario/series_csv.h"

namespace dasr {
namespace {

ScenarioResult RunWithSeries(const Scenario& scenario) {
  RunOptions options;
  options.record_series = true;
  return RunScenario(scenario, options);
}

// Least-squares slope of ln(value(row)) over rows with t in [t0, t1].
template <typename F>
double LogSlope(const std::vector<SeriesRow>& series, double t0, double t1, F value) {
  double n = 0, st = 0, sy = 0, stt = 0, sty = 0;
  for (const SeriesRow& r : series) {
    if (r.t < t0 || r.t > t1) continue;
    const double y = std::log(value(r));
    n += 1;
    st += r.t;
    sy += y;
    stt += r.t * r.t;
    sty += r.t * y;
  }
  return (n * sty - st * sy) / (n * stt - st * st);
}

const SeriesRow& At(const std::vector<SeriesRow>& series, double t) {
  for (const SeriesRow& r : series) {
    if (r.t >= t - 1e-9) return r;
  }
  return series.back();
}

TEST(S1, PrintedSignOfEquation28MakesTheBaseDriftAndErratumE1MakesItDecay) {
  Scenario printed = LoadScenario("S1");
  printed.planner.printed_sign_eq28 = true;
  const ScenarioResult wrong = RunWithSeries(printed);
  const ScenarioResult right = RunWithSeries(LoadScenario("S1"));
  // ERRATA E1: with the printed sign, about 3 cm and 20 deg of base drift within 20 s.
  EXPECT_GT(wrong.metrics.max_base_position_error_m, 0.02);
  EXPECT_GT(wrong.metrics.max_base_attitude_error_deg, 15.0);
  // It grows while the arm moves (until T = 10 s), and no feedback takes it back afterwards.
  EXPECT_GT(At(wrong.series, 10.0).base_position_error.norm(), At(wrong.series, 5.0).base_position_error.norm());
  EXPECT_GT(At(wrong.series, 5.0).base_position_error.norm(), At(wrong.series, 2.0).base_position_error.norm());
  EXPECT_GT(At(wrong.series, 20.0).base_position_error.norm(), 0.5 * wrong.metrics.max_base_position_error_m);
  // With E1 the base is held: what the arm's motion disturbs, the feedback removes.
  EXPECT_LT(right.metrics.max_base_position_error_m, 1e-6);
  EXPECT_LT(right.metrics.max_base_attitude_error_deg, 1e-4);
  EXPECT_LT(At(right.series, 19.0).base_position_error.norm(), 0.01 * right.metrics.max_base_position_error_m);
}

TEST(S1, AfterTheCrossingThePoseFeedbackErrorDecaysAtKe) {
  const Scenario scenario = LoadScenario("S1");
  const ScenarioResult result = RunWithSeries(scenario);
  ASSERT_TRUE(result.metrics.singular_interval_s.has_value());
  const double exit = result.metrics.singular_interval_s->second;
  const double k_e = scenario.planner.k_e[0];
  // Half a second starting 0.1 s after the exit: the error falls by e while the floor that holding
  // the rates sets on the moving path (see TrackingErrorBeforeTheCrossing...) stays near 1% of it.
  const double slope_p = LogSlope(result.series, exit + 0.1, exit + 0.6,
                                  [](const SeriesRow& r) { return r.ee_position_error.norm(); });
  const double slope_q = LogSlope(result.series, exit + 0.1, exit + 0.6,
                                  [](const SeriesRow& r) { return r.ee_rotation_error_deg.norm(); });
  std::printf("measured: S1 decay rate after exit at %.3f s: position %.5f /s, attitude %.5f /s (k_e = %g)\n", exit,
              -slope_p, -slope_q, k_e);
  EXPECT_NEAR(-slope_p, k_e, 0.02 * k_e) << "position log-slope " << slope_p;
  EXPECT_NEAR(-slope_q, k_e, 0.02 * k_e) << "attitude log-slope " << slope_q;
  EXPECT_LT(result.metrics.final_position_error_m, 1e-9);
}

TEST(S1, TheComparisonPlannersErrorStaysAfterTheCrossing) {
  Scenario scenario = LoadScenario("S1");
  scenario.planner = PlannerOptions::ForName("open_loop", scenario.planner);
  const ScenarioResult result = RunWithSeries(scenario);
  ASSERT_TRUE(result.metrics.singular_interval_s.has_value());
  const double exit = result.metrics.singular_interval_s->second;
  const SeriesRow& at_exit = At(result.series, exit);
  const double p0 = at_exit.ee_position_error.norm(), a0 = at_exit.ee_rotation_error_deg.norm();
  ASSERT_GT(p0, 1e-4);
  for (const SeriesRow& r : result.series) {
    if (r.t < exit) continue;
    ASSERT_NEAR(r.ee_position_error.norm(), p0, 0.05 * p0) << "t = " << r.t;
    ASSERT_NEAR(r.ee_rotation_error_deg.norm(), a0, 0.05 * a0) << "t = " << r.t;
  }
}

TEST(S1, MomentumSummedBodyByBodyStaysAtItsInitialValue) {
  for (const char* planner : {"pose_feedback", "open_loop", "sdls"}) {
    Scenario scenario = LoadScenario("S1");
    scenario.planner = PlannerOptions::ForName(planner, scenario.planner);
    const ScenarioResult result = RunScenario(scenario);
    ASSERT_GT(result.metrics.max_body_momentum_Ns, 0.1) << planner;
    std::printf("measured: S1 %s momentum residual %.3e N s, largest body momentum %.3e N s\n", planner,
                result.metrics.momentum_residual, result.metrics.max_body_momentum_Ns);
    EXPECT_LT(result.metrics.momentum_residual, 1e-12 * result.metrics.max_body_momentum_Ns)
        << planner << ": residual " << result.metrics.momentum_residual << " N s, largest body momentum "
        << result.metrics.max_body_momentum_Ns << " N s";
  }
}

TEST(S1, TrackingErrorBeforeTheCrossingIsFirstOrderInTheControlPeriod) {
  // Zero initial error on a feasible, non-singular stretch: the error comes only from holding the
  // rates over each period, so halving the period halves it.
  Scenario coarse = LoadScenario("S1");
  coarse.horizon = 4.5;  // sigma_min(J_m) > xi until 5.3 s
  Scenario fine = coarse;
  fine.control_period = coarse.control_period / 2;
  const ScenarioResult a = RunScenario(coarse), b = RunScenario(fine);
  ASSERT_FALSE(a.metrics.singular_interval_s.has_value());
  const double ratio = a.metrics.max_position_error_m / b.metrics.max_position_error_m;
  std::printf("measured: S1 before the crossing: max error %.4e m at 1 ms, %.4e m at 0.5 ms, ratio %.4f\n",
              a.metrics.max_position_error_m, b.metrics.max_position_error_m, ratio);
  EXPECT_NEAR(ratio, 2.0, 0.05) << a.metrics.max_position_error_m << " m at 1 ms, " << b.metrics.max_position_error_m
                                << " m at 0.5 ms";
  EXPECT_NEAR(a.metrics.max_attitude_error_deg / b.metrics.max_attitude_error_deg, 2.0, 0.05);
  EXPECT_GT(a.metrics.max_position_error_m, 1e-6);  // "a few um at 1 ms on S1 before the crossing"
  EXPECT_LT(a.metrics.max_position_error_m, 1e-5);
}

TEST(S2, TheKnockIsAbsorbedUntilTheBalanceArmRunsOutOfWorkspace) {
  const ScenarioResult result = RunWithSeries(LoadScenario("S2"));
  EXPECT_EQ(result.outcome, RunOutcome::kCompleted);
  // ERRATA P1: the base is held after the pulse, and the hold ends when J_Tw^b turns singular.
  EXPECT_GT(result.metrics.base_hold_s, 2.0);
  EXPECT_EQ(result.metrics.base_hold_end, "balance_arm_singular");
  const SeriesRow& before_loss = At(result.series, 6.05 + result.metrics.base_hold_s - 0.5);
  EXPECT_LT(before_loss.base_position_error.norm(), 1e-3);
  // The momentum residual stays at round-off across the pulse, relative to the body momenta.
  EXPECT_LT(result.metrics.momentum_residual, 1e-12 * result.metrics.max_body_momentum_Ns);
}

// sigma_min(J_Tw^b) from an SVD at the robot's initial state with the balance arm at theta_b: it
// depends on the base attitude only through a rotation, and not on the mission arm.
double SvdSigmaJTwb(const Scenario& scenario, const Eigen::VectorXd& theta_b) {
  RobotState state = scenario.initial;
  state.theta_b = theta_b;
  Kinematics kin(*scenario.robot);
  ComputeKinematics(*scenario.robot, state, &kin);
  const Eigen::Matrix3d JTwb = kin.Hb.topRows<3>();
  using Bounded3 = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 3, 3>;  // Matrix3d: a false GCC 12 warning
  const Eigen::JacobiSVD<Bounded3> svd{Bounded3(JTwb)};
  return svd.singularValues()[2];
}

TEST(S1, MinSigmaJTwbIsTheTrueSmallestSingularValueWhereItIsAttained) {
  constexpr double kTolSigmaRelative = 1e-12;
  const Scenario scenario = LoadScenario("S1");
  const ScenarioResult result = RunWithSeries(scenario);
  const std::vector<SeriesRow>& series = result.series;
  ASSERT_EQ(series.size(), 20000u);
  const auto at = std::min_element(series.begin(), series.end(),
                                   [](const SeriesRow& a, const SeriesRow& b) { return a.sigma_min_JTwb < b.sigma_min_JTwb; });
  EXPECT_EQ(at->sigma_min_JTwb, result.metrics.min_sigma_JTwb);
  // The sample is taken at the period's start: the balance arm is where the previous row left it.
  const Eigen::VectorXd theta_b = at == series.begin() ? scenario.initial.theta_b : std::prev(at)->theta_b;
  const double svd = SvdSigmaJTwb(scenario, theta_b);
  std::printf("measured: S1 min_sigma_JTwb %.6f kg m at t = %.3f s (JacobiSVD there: %.6f)\n", result.metrics.min_sigma_JTwb,
              at->t - scenario.control_period, svd);
  EXPECT_NEAR(result.metrics.min_sigma_JTwb, svd, kTolSigmaRelative * svd);
  EXPECT_NEAR(series.front().sigma_min_JTwb, SvdSigmaJTwb(scenario, scenario.initial.theta_b),
              kTolSigmaRelative * series.front().sigma_min_JTwb);
  // J_m: the run goes below xi, so its smallest value is exact (an SVD's).
  EXPECT_LT(result.metrics.min_sigma_Jm, scenario.planner.xi);
}

// Without a series the planner computes sigma_min(J_Tw^b) exactly only where its lower bound could
// lower the minimum so far (PlannerWorkspace::exact_balance_sigma_below); with one, every period.
// Every metric must come out the same, bit for bit, and the shortcut must have been taken.
TEST(Metrics, AreTheSameWithAndWithoutTheSeries) {
  for (const char* name : {"S1", "S2"}) {
    const Scenario scenario = LoadScenario(name);
    const ScenarioResult with = RunWithSeries(scenario);
    const ScenarioResult without = RunScenario(scenario, RunOptions{});
    ASSERT_TRUE(without.series.empty());
    for (const MetricDef& m : NumericMetrics()) {
      const double a = m.get(with.metrics), b = m.get(without.metrics);
      EXPECT_EQ(std::memcmp(&a, &b, sizeof a), 0) << name << " " << m.name << ": " << a << " against " << b;
    }
    for (const TextMetricDef& m : TextMetrics()) EXPECT_EQ(m.get(with.metrics), m.get(without.metrics)) << name << " " << m.name;
  }
}

TEST(Planner, GivesTheBalanceArmsLowerBoundWhereItCannotLowerTheMinimum) {
  const Scenario scenario = LoadScenario("S1");
  const Planner planner(*scenario.robot, scenario.planner);
  PlannerWorkspace exact(*scenario.robot), bound(*scenario.robot);
  bound.exact_balance_sigma_below = 0.0;
  PlannerInput input;
  input.measured = &scenario.initial;
  Kinematics kin(*scenario.robot);
  ComputeKinematics(*scenario.robot, scenario.initial, &kin);
  input.p_NE = kin.p_NE;
  input.q_NE = Eigen::Quaterniond(kin.R_NE);
  input.desired_base.p_NX = scenario.initial.p_NC0;
  input.desired_base.q_NX = scenario.initial.q_NB;
  input.desired_ee.p_NX = kin.p_NE + Eigen::Vector3d(0.01, 0.0, 0.0);
  input.desired_ee.q_NX = Eigen::Quaterniond(kin.R_NE);
  planner.Observe(scenario.initial, &exact);
  planner.Observe(scenario.initial, &bound);
  const PlannerCommand a = planner.Plan(input, &exact);
  const PlannerCommand b = planner.Plan(input, &bound);
  EXPECT_TRUE(a.balance.sigma_min_exact);
  EXPECT_FALSE(b.balance.sigma_min_exact);
  EXPECT_LT(b.balance.sigma_min, a.balance.sigma_min);  // 1 / |J^-1|_F is below sigma_min for a 3x3 of rank 3
  EXPECT_GT(b.balance.sigma_min, scenario.planner.xi);
  EXPECT_EQ(a.theta_dot_b, b.theta_dot_b);
  EXPECT_EQ(a.wheel_speeds, b.wheel_speeds);
}

TEST(Series, HasTheBalanceArmRatesWheelsAndMomentumColumnsSizedByTheRobot) {
  const Scenario scenario = LoadScenario("S1");
  Scenario short_run = scenario;
  short_run.horizon = 0.05;
  const ScenarioResult result = RunWithSeries(short_run);
  const SeriesTable table = ParseSeriesCsv(SeriesCsvText(result.series));
  for (const char* column : {"sigma_min_Jm_lower_bound", "sigma_min_JTwb", "theta_b1_rad", "theta_b3_rad", "theta_dot_a1_rad_s",
                             "theta_dot_a6_rad_s", "theta_dot_b3_rad_s", "wheel_speed3_rad_s", "F_hat_P1_Ns", "F_hat_L3_Nms",
                             "ee_position_error_m", "base_attitude_error_deg", "momentum_residual"}) {
    EXPECT_NO_THROW(table.Column(column)) << column;
  }
  EXPECT_THROW(table.Column("theta_b4_rad"), std::out_of_range);
  EXPECT_THROW(table.Column("sigma_min_Jm"), std::out_of_range);  // named for what it is: a bound above xi
  ASSERT_EQ(table.rows.size(), result.series.size());
  for (std::size_t i = 0; i < table.rows.size(); ++i) {
    ASSERT_EQ(table.rows[i].size(), table.columns.size()) << "row " << i;
    const SeriesRow& r = result.series[i];
    EXPECT_NEAR(table.rows[i][table.Column("theta_dot_a6_rad_s")], r.theta_dot_a[5], 1e-8 * std::abs(r.theta_dot_a[5]));
    EXPECT_NEAR(table.rows[i][table.Column("theta_b2_rad")], r.theta_b[1], 1e-8 * std::abs(r.theta_b[1]));
  }
  // The applied rates are the planner's (no limits or lag in S1), the joints their integral.
  const SeriesRow& last = result.series.back();
  Eigen::VectorXd integral = scenario.initial.theta_b;
  for (const SeriesRow& r : result.series) integral += scenario.control_period * r.theta_dot_b;
  EXPECT_LT((last.theta_b - integral).norm(), 1e-12);
  EXPECT_EQ(SeriesCsvText(result.series).rfind(SeriesCsvHeader(6, 3, 3), 0), 0u);
}

TEST(Series, FHatIsTheExactMomentumWhenTheScenarioKnowsItExactly) {
  Scenario scenario = LoadScenario("S2");
  scenario.momentum = MomentumKnowledge::kExact;
  scenario.initial_momentum << 0.2, -0.1, 0.05, 0.01, 0.02, -0.03;
  scenario.horizon = 6.2;
  const Disturbance& pulse = scenario.plant.disturbances.at(0);
  const ScenarioResult result = RunWithSeries(scenario);
  ASSERT_EQ(result.outcome, RunOutcome::kCompleted);
  const Vector6d F0 = scenario.initial_momentum;
  const Eigen::Vector3d after_pulse_L = result.series.back().F_hat.tail<3>();
  for (const SeriesRow& r : result.series) {
    const double t_start = r.t - scenario.control_period;  // F_hat is what the planner used over the period
    const double fraction = std::clamp((t_start - pulse.start) / pulse.duration, 0.0, 1.0);
    const Eigen::Vector3d P = F0.head<3>() + fraction * pulse.linear_impulse;
    ASSERT_LT((r.F_hat.head<3>() - P).norm(), 1e-12 * (1.0 + P.norm())) << "t = " << r.t;
    if (t_start <= pulse.start) {
      ASSERT_EQ(r.F_hat.tail<3>(), F0.tail<3>()) << "t = " << r.t;
    }
    if (t_start >= pulse.start + pulse.duration + 1e-9) {
      ASSERT_EQ(r.F_hat.tail<3>(), after_pulse_L) << "t = " << r.t;
    }
  }
  EXPECT_NE(after_pulse_L, F0.tail<3>());
}

TEST(S2, TheSummaryLinePrintsTheBaseHoldAndWhatEndedIt) {
  const ScenarioResult s2 = RunScenario(LoadScenario("S2"));
  const std::string brief = s2.Brief();
  std::printf("measured: S2 %s\n", brief.c_str());
  char expected[128];
  std::snprintf(expected, sizeof expected, "base held %.2f s after the last disturbance (ended: balance_arm_singular)",
                s2.metrics.base_hold_s);
  EXPECT_THAT(brief, ::testing::HasSubstr(expected));
  EXPECT_GT(s2.metrics.base_hold_s, 2.0);
  Scenario s1 = LoadScenario("S1");
  s1.horizon = 0.01;
  EXPECT_THAT(RunScenario(s1).Brief(), ::testing::Not(::testing::HasSubstr("base held")));
}

TEST(Metrics, EveryTableEntryIsAFieldAColumnOrTheIntervalsTwoColumns) {
  std::vector<std::string> names;
  ScenarioMetrics m;
  ForEachMetric(m, [&](const MetricInfo& info, const auto&) {
    names.push_back(info.name);
    EXPECT_GT(std::string(info.label).size(), 0u) << info.name;
  });
  std::vector<std::string> columns;
  for (const MetricDef& d : NumericMetrics()) columns.push_back(d.name);
  std::vector<std::string> texts;
  for (const TextMetricDef& d : TextMetrics()) texts.push_back(d.name);
  int intervals = 0;
  for (const std::string& name : names) {
    const std::size_t at = name.rfind("_interval_s");
    if (at != std::string::npos && at + 11 == name.size()) {  // X_interval_s: the columns X_start_s, X_end_s
      EXPECT_THAT(columns, ::testing::Contains(name.substr(0, at) + "_start_s"));
      EXPECT_THAT(columns, ::testing::Contains(name.substr(0, at) + "_end_s"));
      ++intervals;
    } else if (std::find(texts.begin(), texts.end(), name) == texts.end()) {
      EXPECT_THAT(columns, ::testing::Contains(name));
    }
  }
  EXPECT_EQ(intervals, 5);  // the singular interval and the four rate windows
  EXPECT_EQ(texts.size(), 5u);  // base_hold_end and the four windows' reasons
  EXPECT_EQ(columns.size() + texts.size(), names.size() + intervals);
  const ScenarioMetrics unrun = UnrunMetrics();
  for (const MetricDef& d : NumericMetrics()) {
    if (std::string(d.name) != "steps") {
      EXPECT_TRUE(std::isnan(d.get(unrun))) << d.name;
    }
  }
  EXPECT_EQ(unrun.steps, 0);
  EXPECT_EQ(unrun.base_hold_end, "not_run");
  EXPECT_EQ(unrun.rate_base_position_window, "not_run");
  EXPECT_FALSE(unrun.singular_interval_s.has_value());
}

TEST(Scenario, NumericalFailureIsAResultNotACrash) {
  Scenario scenario = LoadScenario("S1");
  scenario.horizon = 1.0;
  scenario.initial.p_NC0.x() = std::nan("");
  const ScenarioResult result = RunScenario(scenario);
  EXPECT_EQ(result.outcome, RunOutcome::kNumericalFailure);
  EXPECT_NE(result.message.find("non-finite"), std::string::npos) << result.message;
}

TEST(Scenario, WallTimeBudgetEndsTheRun) {
  Scenario scenario = LoadScenario("S1");
  RunOptions options;
  options.max_wall_time_s = 1e-9;
  const ScenarioResult result = RunScenario(scenario, options);
  EXPECT_EQ(result.outcome, RunOutcome::kTimedOut);
  EXPECT_LT(result.metrics.steps, 20000);
}

}  // namespace
}  // namespace dasr

namespace dasr {
namespace {

// S1 on the shipped URDF of the paper robot (campaigns/robots/paper.urdf and its sidecar) gives
// S1's numbers on paper.toml, every metric bit for bit: the URDF reads back to the same robot.
TEST(Scenario, S1OnThePaperRobotsUrdfGivesTheSameNumbers) {
  const std::string source = "builtin:campaigns/scenarios/S1.toml";
  std::string text = ReadSource(source);
  const std::string toml_robot = "robot = \"../robots/paper.toml\"";
  ASSERT_NE(text.find(toml_robot), std::string::npos);
  text.replace(text.find(toml_robot), toml_robot.size(), "robot = \"../robots/paper.urdf\"");
  const Scenario on_toml = LoadScenario("S1"), on_urdf = ParseScenario(text, source);
  ASSERT_EQ(on_urdf.robot_texts.size(), 2u);  // the URDF and its sidecar, both in a campaign's hash
  const ScenarioResult a = RunScenario(on_toml, RunOptions{}), b = RunScenario(on_urdf, RunOptions{});
  ASSERT_EQ(b.outcome, RunOutcome::kCompleted) << b.message;
  int compared = 0;
  for (const MetricDef& m : NumericMetrics()) {
    const double x = m.get(a.metrics), y = m.get(b.metrics);
    if (std::isnan(x)) {
      EXPECT_TRUE(std::isnan(y)) << m.name;
    } else {
      EXPECT_EQ(x, y) << m.name;
    }
    ++compared;
  }
  EXPECT_GT(compared, 30);
  EXPECT_EQ(a.Brief(), b.Brief());
}

}  // namespace
}  // namespace dasr
