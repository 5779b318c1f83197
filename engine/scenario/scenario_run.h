#pragma once

#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <string>

#include "path/line_slerp_path.h"
#include "scenario/decay_window.h"
#include "scenario/run_scenario.h"
#include "stl/monitor.h"

namespace dasr {

/// The base-hold bookkeeping of ERRATA P1: the first interval after `start` [s] in which the base
/// stays within tolerance, and what ended it (ScenarioMetrics::base_hold_end).
struct HoldTracker {
  double start = 0.0;
  bool holding = false, ended = false;
  double hold_begin = 0.0, hold_s = 0.0;
  std::string end = "never_held";

  void Sample(double t, bool within, const char* reason_if_lost) {
    if (ended || t < start) return;
    if (within && !holding) {
      holding = true;
      hold_begin = t;
      end = "horizon";
    } else if (!within && holding) {
      holding = false;
      ended = true;
      end = reason_if_lost;
    }
    if (holding) hold_s = t - hold_begin;
  }
};

/// One run of a scenario as named steps, called in order by Run(): per period PlanPeriod, StepAndMeasure,
/// AccumulatePeriod, RecordSeriesRow and WithinBudget; Finish once. RunScenario() is its public face.
/// Not thread-safe; one per run.
class ScenarioRun {
 public:
  /// Sets up the desired paths (the end effector's; the base held at its initial pose), the plant,
  /// the planner and the trackers. The scenario must be valid and outlive the run.
  ScenarioRun(const Scenario& scenario, const RunOptions& options);

  /// Runs every period from t = 0 to the horizon, or until a failure or the budget ends it.
  ScenarioResult Run();

 private:
  /// Measures the plant, updates the momentum the planner uses (REFERENCE.md S2) and plans period k;
  /// accumulates the planned metrics. False, with the outcome set, if the controller throws or its
  /// rates are of the wrong size or not finite.
  bool PlanPeriod(long long k);
  /// Holds the planned rates over the period and samples the errors at its end (t1) against the
  /// desired poses then. False, with the outcome set, on a non-finite state, a singular H_0 or divergence.
  bool StepAndMeasure(double t1);
  /// Calls the controller for period k (at t) into command_; false, with the outcome set, if it throws
  /// or returns rates of the wrong size. Fills sigma_min where the controller left it NaN.
  bool CallController(double t);
  /// The events of the period that starts at t which excite the error channels (a pulse, the mission
  /// or balance arm in its singular region, the path moving): they restart the decay windows.
  void MarkEvents(double t, const PlannerCommand& cmd);
  /// The measured metrics, the base hold (ERRATA P1) and the decay-rate windows at t1.
  void AccumulatePeriod(double t1);
  /// Appends the period's SeriesRow, when the series is recorded.
  void RecordSeriesRow(double t1);
  /// False, with the outcome set, once the wall-time budget is spent (checked every 256 periods).
  bool WithinBudget(long long k, double t1);
  /// The finished metrics: steps, the base hold and the decay rates.
  void Finish();
  void Fail(RunOutcome outcome, std::string message);

  const Scenario& scenario_;
  const RunOptions options_;
  const std::chrono::steady_clock::time_point wall_start_ = std::chrono::steady_clock::now();
  const double h_;
  const LineSlerpPath path_;
  PoseAndTwist desired_base_;
  // With the planner's model equal to the plant's robot and an exact base measurement, the planner's
  // kinematics are the plant's: reused rather than computed twice.
  const bool shared_kinematics_;
  std::unique_ptr<Plant> plant_;
  std::unique_ptr<Controller> controller_;  // null if its factory threw: controller_error_ says why
  std::string controller_error_;
  Kinematics kin_;            // the planner's model at the measured state, unless shared_kinematics_
  PlannerCommand command_;    // the controller's output, sized for the planner's robot
  PlantMeasurement measured_;
  PlannerInput input_;
  const PlannerCommand* cmd_ = nullptr;
  Vector6d F_hat_ = Vector6d::Zero();
  const double filter_gain_;
  RobotVelocity commanded_;
  Vector6d e_ee_ = Vector6d::Zero(), e_base_ = Vector6d::Zero();  // at the end of the period [m; MRP]
  MetricSamples samples_;
  HoldTracker hold_;
  // The decay windows of the end-effector and base position and attitude errors (|e_p| [m], |MRP|).
  DecayWindow ee_p_, ee_q_, base_p_, base_q_;
  const double path_moves_until_;  // [s]: the path's duration, or 0 if it stays at its start
  const double pulse_settle_;      // [s]: after a pulse, the momentum estimate's transient
  long long steps_taken_ = 0;
  std::vector<stl::Monitor> monitors_;  // one per RunOptions::formulas
  bool exact_balance_sigma_ = false;    // every period's exact sigma_min(J_Tw^b): the series or a monitor reads it
  ScenarioResult result_;
};

}  // namespace dasr
