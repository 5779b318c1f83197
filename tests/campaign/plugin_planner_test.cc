// A planner registered from outside the engine (planner/controller.h): it runs in scenarios and
// campaigns by name, its own options are read and dispersed, and a controller that throws, returns
// NaN or the wrong size fails its trial only.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <mutex>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "analysis/early_stop.h"
#include "campaign/campaign.h"
#include "campaign/ledger.h"
#include "campaign/run_campaign.h"
#include "campaign/trial.h"
#include "common/input_error.h"
#include "planner/controller.h"
#include "scenario/run_scenario.h"
#include "scenario/scenario_file.h"

namespace dasr {
namespace {

// What "test_faulty" does wrong, by its option "fault".
enum Fault { kNone = 0, kThrows = 1, kNan = 2, kWrongSize = 3, kFactoryThrows = 4, kHidesSigma = 5, kFactoryThrowsInt = 6 };

// The shipped pose_feedback planner behind the interface, with a fault injected from t = at_s.
class Faulty final : public Controller {
 public:
  Faulty(const Robot& robot, const PlannerOptions& options)
      : inner_(MakeController(robot, PlannerOptions::ForName("pose_feedback", options))),
        fault_(static_cast<int>(options.Option("fault"))),
        at_s_(options.Option("at_s")) {}
  void Plan(const PlannerInput& in, PlannerCommand* out) override {
    inner_->Plan(in, out);
    if (fault_ == kHidesSigma) out->mission.sigma_min = out->balance.sigma_min = std::numeric_limits<double>::quiet_NaN();
    if (in.t < at_s_) return;
    if (fault_ == kThrows) throw std::runtime_error("the controller's own complaint");
    if (fault_ == kNan) out->theta_dot_b[1] = std::numeric_limits<double>::quiet_NaN();
    if (fault_ == kWrongSize) out->theta_dot_a.resize(5);
  }

 private:
  std::unique_ptr<Controller> inner_;
  int fault_;
  double at_s_;
};

void RegisterTestPlanners() {
  static std::once_flag once;
  std::call_once(once, [] {
    PlannerDefinition d;
    d.description = "pose_feedback with a fault injected (tests)";
    d.options = {{"fault", 0.0, "", "0 none, 1 throws, 2 NaN, 3 wrong size, 4 factory throws, 5 hides sigma, 6 factory throws an int", 0.0, 6.0},
                 {"at_s", 0.25, "s", "when the fault starts", 0.0, 100.0}};
    d.make = [](const Robot& robot, const PlannerOptions& options) -> std::unique_ptr<Controller> {
      if (static_cast<int>(options.Option("fault")) == kFactoryThrows) throw std::invalid_argument("fault 4 refuses to be made");
      if (static_cast<int>(options.Option("fault")) == kFactoryThrowsInt) throw 6;
      return std::make_unique<Faulty>(robot, options);
    };
    RegisterPlanner("test_faulty", d);
  });
}

// S1 over one second with the planner `planner` and its [planner.options] `options`.
std::string ScenarioText(const std::string& planner, const std::string& options) {
  return R"(name = "S1_short"
robot = "builtin:campaigns/robots/paper.toml"
control_period_s = 0.001
horizon_s = 1.0
[path]
duration_s = 10.0
[path.goal]
mission_arm_joints_rad = [-0.360817, 1.045017, 0.161162, -0.281598, 0.5, -2.476864]
turn_axis = [1.0, 0.0, 0.0]
turn_angle_rad = 0.01
[planner]
name = ")" + planner + "\"\n" + (options.empty() ? "" : "[planner.options]\n" + options + "\n");
}

std::string WriteFile(const std::filesystem::path& path, const std::string& text) {
  std::filesystem::create_directories(path.parent_path());
  std::ofstream(path) << text;
  return path.string();
}

TEST(PluginPlanner, WrappingTheShippedPlannerGivesItsMetricsBitForBit) {
  RegisterTestPlanners();
  const ScenarioResult shipped = RunScenario(ParseScenario(ScenarioText("pose_feedback", ""), "a.toml"), RunOptions{});
  const ScenarioResult plugin = RunScenario(ParseScenario(ScenarioText("test_faulty", ""), "b.toml"), RunOptions{});
  ASSERT_EQ(plugin.outcome, RunOutcome::kCompleted) << plugin.message;
  EXPECT_EQ(plugin.planner, "test_faulty");
  EXPECT_EQ(plugin.metrics.max_position_error_m, shipped.metrics.max_position_error_m);
  EXPECT_EQ(plugin.metrics.final_position_error_m, shipped.metrics.final_position_error_m);
  EXPECT_EQ(plugin.metrics.max_base_position_error_m, shipped.metrics.max_base_position_error_m);
  EXPECT_EQ(plugin.metrics.min_sigma_Jm, shipped.metrics.min_sigma_Jm);
  EXPECT_EQ(plugin.metrics.momentum_residual, shipped.metrics.momentum_residual);
}

TEST(PluginPlanner, TheHarnessComputesTheSigmasAControllerDoesNotReport) {
  RegisterTestPlanners();
  const ScenarioResult shipped = RunScenario(ParseScenario(ScenarioText("pose_feedback", ""), "a.toml"), RunOptions{});
  const ScenarioResult hidden = RunScenario(ParseScenario(ScenarioText("test_faulty", "fault = 5"), "b.toml"), RunOptions{});
  ASSERT_EQ(hidden.outcome, RunOutcome::kCompleted) << hidden.message;
  // The shipped planner's smallest sigma_min(J_Tw^b) met is exact, its J_m's too below xi (S1 passes
  // it only after 1 s, so here both are exact or a bound that the SVD's value may only exceed).
  EXPECT_NEAR(hidden.metrics.min_sigma_JTwb, shipped.metrics.min_sigma_JTwb, 1e-12 * shipped.metrics.min_sigma_JTwb);
  EXPECT_GE(hidden.metrics.min_sigma_Jm, shipped.metrics.min_sigma_Jm * (1 - 1e-12));
  EXPECT_GT(hidden.metrics.min_sigma_Jm, 0.0);
  EXPECT_EQ(hidden.metrics.max_position_error_m, shipped.metrics.max_position_error_m);  // the rates are the same
}

TEST(PluginPlanner, ItsOptionsAreReadAndChecked) {
  RegisterTestPlanners();
  const Scenario s = ParseScenario(ScenarioText("test_faulty", "at_s = 0.5"), "s.toml");
  EXPECT_EQ(s.planner.Option("at_s"), 0.5);
  EXPECT_EQ(s.planner.Option("fault"), 0.0);  // the declared default
  EXPECT_THROW(s.planner.Option("gain"), std::out_of_range);
  auto message = [](const std::string& planner, const std::string& options) {
    try {
      ParseScenario(ScenarioText(planner, options), "s.toml");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  const std::string unknown = message("test_faulty", "gain = 1.0");
  EXPECT_NE(unknown.find("s.toml:14: planner.options.gain: planner 'test_faulty' has no such option (its options: fault, at_s)"),
            std::string::npos) << unknown;
  const std::string range = message("test_faulty", "at_s = -1");
  EXPECT_NE(range.find("planner.options.at_s: must be in [0, 100] s (got -1)"), std::string::npos) << range;
  const std::string text = message("test_faulty", "at_s = \"soon\"");
  EXPECT_NE(text.find("planner.options.at_s"), std::string::npos) << text;
  const std::string none = message("pose_feedback", "fault = 1");
  EXPECT_NE(none.find("planner 'pose_feedback' has no such option (it has none)"), std::string::npos) << none;
  const std::string refused = message("test_faulty", "fault = 4");
  EXPECT_NE(refused.find("s.toml: [planner]: planner 'test_faulty' refused this scenario: fault 4 refuses to be made"),
            std::string::npos) << refused;
  const std::string name = message("mine", "");
  EXPECT_NE(name.find("planner.name"), std::string::npos) << name;
  EXPECT_NE(name.find("test_faulty"), std::string::npos) << name;  // the known names include the plug-in
}

TEST(PluginPlanner, AFactoryThrowingAnythingFailsTheLoadOrTheRunNotTheProgram) {
  RegisterTestPlanners();
  try {
    ParseScenario(ScenarioText("test_faulty", "fault = 6"), "s.toml");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("s.toml: [planner]: planner 'test_faulty' refused this scenario: its factory threw a "
                                         "non-standard exception"),
              std::string::npos) << e.what();
  }
  Scenario s = ParseScenario(ScenarioText("test_faulty", ""), "s.toml");
  s.planner.options[0].second = kFactoryThrowsInt;  // as a campaign's dispersion would set it
  const ScenarioResult r = RunScenario(s, RunOptions{});
  EXPECT_EQ(r.outcome, RunOutcome::kNumericalFailure);
  EXPECT_EQ(r.message, "planner 'test_faulty' could not be made: its factory threw a non-standard exception");
  EXPECT_EQ(r.metrics.steps, 0);
}

TEST(PluginPlanner, RegistrationRefusesTakenAndMalformedNames) {
  RegisterTestPlanners();
  PlannerDefinition d;
  d.make = [](const Robot& robot, const PlannerOptions& o) -> std::unique_ptr<Controller> { return MakeController(robot, o); };
  EXPECT_THROW(RegisterPlanner("test_faulty", d), std::invalid_argument);
  EXPECT_THROW(RegisterPlanner("pose_feedback", d), std::invalid_argument);
  EXPECT_THROW(RegisterPlanner("has space", d), std::invalid_argument);
  PlannerDefinition bad_default = d;
  bad_default.options = {{"gain", 5.0, "", "", 0.0, 1.0}};
  EXPECT_THROW(RegisterPlanner("test_bad_default", bad_default), std::invalid_argument);
  EXPECT_THROW(RegisterPlanner("test_no_factory", PlannerDefinition{}), std::invalid_argument);
}

// Each fault, chosen per trial by dispersing the planner's option: the campaign finishes, and each
// trial is a numerical failure that says what the controller did.
TEST(PluginPlanner, AFaultyControllerFailsItsTrialNotTheCampaign) {
  RegisterTestPlanners();
  const std::filesystem::path dir = ::testing::TempDir() + "plugin_planner_campaign";
  std::filesystem::remove_all(dir);
  WriteFile(dir / "scenario.toml", ScenarioText("test_faulty", ""));
  const std::string campaign_path = WriteFile(dir / "campaign.toml", R"(name = "faults"
scenario = "scenario.toml"
trials = 12
seed = 7
requirements = ["final_position_error_m < 1"]
[[dispersions]]
parameter = "planner.options.fault"
distribution = "choice"
values = [0, 1, 2, 3, 4]
mode = "set"
unit = "1"
[[dispersions]]
parameter = "planner.options.at_s"
distribution = "uniform"
low = 0.1
high = 0.5
mode = "set"
unit = "s"
)");
  const Campaign c = LoadCampaign(campaign_path);
  CampaignRunOptions options;
  options.out_dir = (dir / "out").string();
  options.threads = 2;
  options.progress = false;
  options.stop_rule = analysis::MakeEarlyStopRule;
  RunCampaign(c, options);
  const std::vector<Ledger::Row> rows = Ledger(options.out_dir).Rows();
  ASSERT_EQ(rows.size(), 12u);
  int seen[5] = {0, 0, 0, 0, 0};
  for (const Ledger::Row& row : rows) {
    const int fault = nlohmann::json::parse(row.inputs).at("planner.options.fault").get<int>();
    ASSERT_TRUE(fault >= 0 && fault <= 4) << row.inputs;
    ++seen[fault];
    if (fault == kNone) {
      EXPECT_EQ(row.outcome, "pass") << row.detail;
      continue;
    }
    EXPECT_EQ(row.outcome, "numerical_failure");
    const char* expected[] = {"", "planner 'test_faulty' threw at t = ", "planner 'test_faulty' returned non-finite rates at t = ",
                              "planner 'test_faulty' returned 5 mission-arm rates at t = ",
                              "planner 'test_faulty' could not be made: fault 4 refuses to be made"};
    EXPECT_NE(row.detail.find(expected[fault]), std::string::npos) << row.detail;
    if (fault == kThrows) {
      EXPECT_NE(row.detail.find("the controller's own complaint"), std::string::npos) << row.detail;
    }
  }
  for (int f = 0; f < 5; ++f) EXPECT_GT(seen[f], 0) << "fault " << f << " was never drawn in 12 trials";
}

}  // namespace
}  // namespace dasr
