#include "scenario/scenario_run.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <numbers>
#include <tuple>

#include "math/mrp.h"
#include "math/smallest_singular_value.h"
#include "robot/momentum.h"

namespace dasr {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;
constexpr double kDivergedPosition = 1e3;  // [m]: an error this large is divergence, not tracking
// A decay window starts this many time constants of the momentum filter after a pulse (the
// estimate's own transient, about exp(-t / tau), has then died out against the loop's decay) and of
// the actuator lag after any event.
constexpr double kSettleTimeConstants = 8.0;
// The floor under an error without sensor noise: round-off in m and in MRP units.
constexpr double kRoundOffFloor = 1e-13;

// Rotation vector [deg] of the MRP sigma: 4 atan|sigma| sigma/|sigma|.
Eigen::Vector3d RotationVectorDeg(const Eigen::Vector3d& sigma) {
  const double n = sigma.norm();
  if (n == 0.0) return Eigen::Vector3d::Zero();
  return (MrpAngle(sigma) * kRadToDeg / n) * sigma;
}

// The desired end-effector path: from the initial pose (planner's model) to the scenario's goal.
LineSlerpPath DesiredPath(const Scenario& scenario) {
  Kinematics initial_kin(*scenario.robot);
  ComputeKinematics(*scenario.robot, scenario.initial, &initial_kin);
  Eigen::Vector3d p_goal;
  Eigen::Quaterniond q_goal;
  ResolveGoal(scenario, &p_goal, &q_goal);
  return LineSlerpPath(initial_kin.p_NE, Eigen::Quaterniond(initial_kin.R_NE), p_goal, q_goal, scenario.path_duration);
}

// The end of the scenario's last pulse [s] (0 without pulses).
double LastPulseEnd(const Scenario& scenario) {
  double end = 0.0;
  for (const Disturbance& d : scenario.plant.disturbances) end = std::max(end, d.start + d.duration);
  return end;
}

// Whether the desired path goes anywhere in its `duration` [s].
bool PathMoves(const LineSlerpPath& path, double duration) {
  const PoseAndTwist start = path.At(0.0), goal = path.At(duration);
  return start.p_NX != goal.p_NX || start.q_NX.coeffs() != goal.q_NX.coeffs();
}

// A channel's decay window with its floor: the sensor noise's standard deviation, or round-off.
DecayWindow::Options WindowWithFloor(double noise) {
  DecayWindow::Options options;
  options.floor = std::max(kRoundOffFloor, noise);
  return options;
}

}  // namespace

ScenarioRun::ScenarioRun(const Scenario& scenario, const RunOptions& options)
    : scenario_(scenario),
      options_(options),
      h_(scenario.control_period),
      path_(DesiredPath(scenario)),
      shared_kinematics_(scenario.robot == scenario.plant_robot && scenario.plant.base_position_noise == 0.0 &&
                         scenario.plant.base_attitude_noise == 0.0),
      plant_(MakePlant(*scenario.plant_robot, scenario.plant, scenario.initial, scenario.initial_momentum)),
      kin_(*scenario.robot),
      filter_gain_(scenario.momentum_filter_time_constant > 0.0 ? 1.0 - std::exp(-h_ / scenario.momentum_filter_time_constant)
                                                                : 1.0),  // tau = 0: no filter
      commanded_(RobotVelocity::Zero(*scenario.robot)),
      ee_p_(WindowWithFloor(scenario.plant.ee_position_noise)),
      ee_q_(WindowWithFloor(scenario.plant.ee_attitude_noise)),
      base_p_(WindowWithFloor(scenario.plant.base_position_noise)),
      base_q_(WindowWithFloor(scenario.plant.base_attitude_noise)),
      path_moves_until_(PathMoves(path_, scenario.path_duration) ? scenario.path_duration : 0.0),
      pulse_settle_(kSettleTimeConstants * (scenario.momentum == MomentumKnowledge::kExact
                                                ? 0.0
                                                : scenario.momentum_filter_time_constant)) {
  desired_base_.p_NX = scenario.initial.p_NC0;
  desired_base_.q_NX = scenario.initial.q_NB.normalized();
  input_.desired_base = desired_base_;
  input_.period = h_;
  input_.robot = scenario.robot.get();
  command_.theta_dot_a = Eigen::VectorXd::Zero(scenario.robot->num_joints(ArmId::kMission));
  command_.theta_dot_b = Eigen::VectorXd::Zero(scenario.robot->num_joints(ArmId::kBalance));
  command_.wheel_speeds = Eigen::VectorXd::Zero(scenario.robot->num_wheels());
  try {
    controller_ = MakeController(*scenario.robot, scenario.planner);
  } catch (const std::exception& e) {
    controller_error_ = fmt::format("planner '{}' could not be made: {}", scenario.planner.name, e.what());
  } catch (...) {
    controller_error_ = fmt::format("planner '{}' could not be made: its factory threw a non-standard exception", scenario.planner.name);
  }
  hold_.start = LastPulseEnd(scenario);
  result_.planner = scenario.planner.name;
  result_.disturbances = static_cast<int>(scenario.plant.disturbances.size());
  StartMetrics(&result_.metrics);
  exact_balance_sigma_ = options.record_series;
  for (const stl::Formula* f : options.formulas) {
    monitors_.emplace_back(*f, stl::AnchorsOf(scenario), h_);
    exact_balance_sigma_ = exact_balance_sigma_ || f->Reads("sigma_min_JTwb");
  }
}

void ScenarioRun::Fail(RunOutcome outcome, std::string message) {
  result_.outcome = outcome;
  result_.message = std::move(message);
}

bool ScenarioRun::PlanPeriod(long long k) {
  const double t = static_cast<double>(k) * h_;
  plant_->Measure(&measured_);
  const Kinematics& kin = shared_kinematics_ ? plant_->kinematics() : ComputeKinematics(*scenario_.robot, measured_.state, &kin_);
  if (scenario_.momentum == MomentumKnowledge::kExact) {
    input_.F = plant_->momentum();
  } else {
    if (k > 0) {  // F_meas from the previous period's measured V0 and commanded rates (REFERENCE.md S2)
      commanded_.V0 = measured_.V0;
      F_hat_ += (MomentumFromMap(kin, commanded_) - F_hat_) * filter_gain_;
    }
    input_.F = F_hat_;
  }
  input_.measured = &measured_.state;
  input_.p_NE = measured_.p_NE;
  input_.q_NE = measured_.q_NE;
  input_.kinematics = &kin;
  input_.desired_ee = path_.At(t);
  input_.t = t;
  // The metric is the smallest sigma_min(J_Tw^b) met, so its exact value is needed only where the
  // planner's lower bound could lower it; the series and a monitor reading it take every period's.
  input_.exact_balance_sigma_below = exact_balance_sigma_ ? std::numeric_limits<double>::infinity()
                                                          : result_.metrics.min_sigma_JTwb;
  if (!CallController(t)) return false;
  const PlannerCommand& cmd = command_;
  cmd_ = &cmd;
  commanded_.theta_dot_a = cmd.theta_dot_a;
  commanded_.theta_dot_b = cmd.theta_dot_b;
  commanded_.wheel_speeds = cmd.wheel_speeds;

  samples_.t_start = t;
  samples_.singular = cmd.mission.sigma_min < scenario_.planner.xi;
  samples_.singular_period_s = samples_.singular ? h_ : 0.0;
  samples_.sigma_min_Jm = cmd.mission.sigma_min;
  samples_.sigma_min_JTwb = cmd.balance.sigma_min;
  AccumulateMetrics<MetricPhase::kPlanned>(samples_, &result_.metrics);
  MarkEvents(t, cmd);
  if (!cmd.theta_dot_a.allFinite() || !cmd.theta_dot_b.allFinite() || !cmd.wheel_speeds.allFinite()) {
    Fail(RunOutcome::kNumericalFailure, fmt::format("planner '{}' returned non-finite rates at t = {:.3f} s", scenario_.planner.name, t));
    return false;
  }
  return true;
}

bool ScenarioRun::CallController(double t) {
  const std::string& name = scenario_.planner.name;
  command_.mission = command_.balance = DampedInverseInfo{std::numeric_limits<double>::quiet_NaN(), false, false};
  try {
    controller_->Plan(input_, &command_);
  } catch (const std::exception& e) {
    Fail(RunOutcome::kNumericalFailure, fmt::format("planner '{}' threw at t = {:.3f} s: {}", name, t, e.what()));
    return false;
  } catch (...) {
    Fail(RunOutcome::kNumericalFailure, fmt::format("planner '{}' threw a non-standard exception at t = {:.3f} s", name, t));
    return false;
  }
  const Robot& robot = *scenario_.robot;
  for (const auto& [rates, size, what] : {std::tuple{&command_.theta_dot_a, robot.num_joints(ArmId::kMission), "mission-arm rates"},
                                          std::tuple{&command_.theta_dot_b, robot.num_joints(ArmId::kBalance), "balance-arm rates"},
                                          std::tuple{&command_.wheel_speeds, robot.num_wheels(), "wheel speeds"}}) {
    if (rates->size() != size) {
      Fail(RunOutcome::kNumericalFailure,
           fmt::format("planner '{}' returned {} {} at t = {:.3f} s, the robot has {}", name, rates->size(), what, t, size));
      return false;
    }
  }
  // What a controller does not report, the harness computes exactly from the kinematics.
  const Kinematics& kin = *input_.kinematics;
  const auto fill = [this](const Eigen::MatrixXd& J, DampedInverseInfo* info) {  // allocates: plug-ins only
    if (!J.allFinite()) return;
    info->sigma_min = SmallestSingularValueOrBound(J, scenario_.planner.xi, &info->sigma_min_exact);
    info->damped = false;
  };
  if (std::isnan(command_.mission.sigma_min)) fill(kin.Jm, &command_.mission);
  if (std::isnan(command_.balance.sigma_min)) fill(kin.Hb.topRows<3>(), &command_.balance);
  return true;
}

void ScenarioRun::MarkEvents(double t, const PlannerCommand& cmd) {
  const double lag_settle = kSettleTimeConstants * scenario_.plant.actuator_time_constant;
  for (const Disturbance& d : scenario_.plant.disturbances) {
    if (d.start < t + h_ && t < d.start + d.duration) {  // the pulse acts during this period
      const double end = d.start + d.duration, settle = std::max(pulse_settle_, lag_settle);
      for (DecayWindow* w : {&ee_p_, &ee_q_, &base_p_, &base_q_}) w->Event(end, settle);
    }
  }
  if (samples_.singular || t < path_moves_until_) {
    ee_p_.Event(t, lag_settle);
    ee_q_.Event(t, lag_settle);
  }
  if (cmd.balance.sigma_min < scenario_.planner.xi) {  // the base can no longer be held (ERRATA P1)
    base_p_.End("balance_arm_singular");
    base_q_.End("balance_arm_singular");
  }
}

bool ScenarioRun::StepAndMeasure(double t1) {
  plant_->Step(cmd_->theta_dot_a, cmd_->theta_dot_b, cmd_->wheel_speeds, h_);
  ++steps_taken_;
  const PoseAndTwist desired = path_.At(t1);
  const Kinematics& truth = plant_->kinematics();
  e_ee_ = PoseError(truth.p_NE, Eigen::Quaterniond(truth.R_NE), desired);
  e_base_ = PoseError(truth.p_NC0, plant_->state().q_NB, desired_base_);
  MetricSamples& s = samples_;
  s.ee_position_error_m = e_ee_.head<3>().norm();
  s.ee_attitude_error_deg = AttitudeErrorAngle(e_ee_) * kRadToDeg;
  s.base_position_error_m = e_base_.head<3>().norm();
  s.base_attitude_error_deg = AttitudeErrorAngle(e_base_) * kRadToDeg;
  s.momentum_residual_Ns = plant_->MomentumResidual(&s.body_momentum_Ns);
  if (!std::isfinite(s.ee_position_error_m + s.ee_attitude_error_deg + s.base_position_error_m + s.base_attitude_error_deg +
                     s.momentum_residual_Ns) ||
      !plant_->velocity().V0.allFinite()) {
    Fail(RunOutcome::kNumericalFailure, fmt::format("non-finite state at t = {:.3f} s", t1));
    return false;
  }
  if (!plant_->failure().empty()) {
    Fail(RunOutcome::kNumericalFailure, plant_->failure());
    return false;
  }
  if (plant_->H0_singular()) {
    Fail(RunOutcome::kNumericalFailure, fmt::format("singular H_0 at t = {:.3f} s", t1));
    return false;
  }
  if (s.ee_position_error_m > kDivergedPosition || s.base_position_error_m > kDivergedPosition) {
    Fail(RunOutcome::kNumericalFailure, fmt::format("divergence at t = {:.3f} s (error {:.3g} m)", t1,
                                                    std::max(s.ee_position_error_m, s.base_position_error_m)));
    return false;
  }
  return true;
}

void ScenarioRun::AccumulatePeriod(double t1) {
  const RobotVelocity& applied = plant_->velocity();
  double joint_rate = 0.0;
  if (applied.theta_dot_a.size() > 0) joint_rate = applied.theta_dot_a.cwiseAbs().maxCoeff();
  if (applied.theta_dot_b.size() > 0) joint_rate = std::max(joint_rate, applied.theta_dot_b.cwiseAbs().maxCoeff());
  samples_.joint_rate_rad_s = joint_rate;
  samples_.wheel_speed_rad_s = applied.wheel_speeds.size() > 0 ? applied.wheel_speeds.cwiseAbs().maxCoeff() : 0.0;
  double rate_error = 0.0;  // the joints' rates against the planner's command
  if (applied.theta_dot_a.size() > 0) rate_error = (applied.theta_dot_a - cmd_->theta_dot_a).cwiseAbs().maxCoeff();
  if (applied.theta_dot_b.size() > 0) {
    rate_error = std::max(rate_error, (applied.theta_dot_b - cmd_->theta_dot_b).cwiseAbs().maxCoeff());
  }
  samples_.joint_rate_error_rad_s = rate_error;
  samples_.torque_limited_period_s = plant_->torque_limited_s();
  AccumulateMetrics<MetricPhase::kMeasured>(samples_, &result_.metrics);
  for (stl::Monitor& m : monitors_) m.Add(samples_);

  const bool within = samples_.base_position_error_m < scenario_.base_hold_position_tolerance &&
                      AttitudeErrorAngle(e_base_) < scenario_.base_hold_attitude_tolerance;
  const char* reason = cmd_->balance.sigma_min < scenario_.planner.xi ? "balance_arm_singular"
                       : plant_->joint_rate_limited()                  ? "joint_rate_limit"
                       : plant_->torque_limited_s() > 0.0              ? "torque_limit"
                       : plant_->wheel_speed_limited()                 ? "wheel_speed_limit"
                                                                      : "drift";
  hold_.Sample(t1, within, reason);
  ee_p_.Add(t1, e_ee_.head<3>().norm());
  ee_q_.Add(t1, e_ee_.tail<3>().norm());
  base_p_.Add(t1, e_base_.head<3>().norm());
  base_q_.Add(t1, e_base_.tail<3>().norm());
}

void ScenarioRun::RecordSeriesRow(double t1) {
  if (!options_.record_series) return;
  const RobotVelocity& applied = plant_->velocity();
  SeriesRow& row = result_.series.emplace_back();
  row.t = t1;
  row.ee_position_error = e_ee_.head<3>();
  row.ee_rotation_error_deg = RotationVectorDeg(e_ee_.tail<3>());
  row.V0 = applied.V0;
  row.base_position_error = e_base_.head<3>();
  row.base_rotation_error_deg = RotationVectorDeg(e_base_.tail<3>());
  row.sigma_min_Jm_lower_bound = cmd_->mission.sigma_min;
  row.momentum_residual = samples_.momentum_residual_Ns;
  row.sigma_min_JTwb = cmd_->balance.sigma_min;
  row.joint_rate_error = samples_.joint_rate_error_rad_s;
  row.theta_b = plant_->state().theta_b;
  row.theta_dot_a = applied.theta_dot_a;
  row.theta_dot_b = applied.theta_dot_b;
  row.wheel_speeds = applied.wheel_speeds;
  row.F_hat = input_.F;
}

bool ScenarioRun::WithinBudget(long long k, double t1) {
  if (options_.max_wall_time_s <= 0.0 || (k & 255) != 255) return true;
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start_).count();
  if (elapsed <= options_.max_wall_time_s) return true;
  Fail(RunOutcome::kTimedOut, fmt::format("wall-time budget of {:.3g} s spent at t = {:.3f} s", options_.max_wall_time_s, t1));
  return false;
}

void ScenarioRun::Finish() {
  samples_.steps = steps_taken_;
  samples_.base_hold_s = hold_.hold_s;
  samples_.base_hold_end = hold_.end;
  auto finish = [](const DecayWindow& w, double* rate, MetricInterval* window, std::string* reason) {
    *rate = w.Rate();
    *window = std::isfinite(w.start()) ? MetricInterval(std::make_pair(w.start(), w.end())) : std::nullopt;
    *reason = w.Reason();
  };
  finish(ee_p_, &samples_.rate_ee_position_per_s, &samples_.rate_ee_position_window_s, &samples_.rate_ee_position_window);
  finish(ee_q_, &samples_.rate_ee_attitude_per_s, &samples_.rate_ee_attitude_window_s, &samples_.rate_ee_attitude_window);
  finish(base_p_, &samples_.rate_base_position_per_s, &samples_.rate_base_position_window_s, &samples_.rate_base_position_window);
  finish(base_q_, &samples_.rate_base_attitude_per_s, &samples_.rate_base_attitude_window_s, &samples_.rate_base_attitude_window);
  AccumulateMetrics<MetricPhase::kFinished>(samples_, &result_.metrics);
  const bool completed = result_.outcome == RunOutcome::kCompleted && steps_taken_ > 0;
  for (stl::Monitor& m : monitors_) {
    result_.robustness.push_back(completed ? m.Finish() : -std::numeric_limits<double>::infinity());
  }
}

ScenarioResult ScenarioRun::Run() {
  if (controller_ == nullptr) {
    Fail(RunOutcome::kNumericalFailure, controller_error_);
    Finish();
    return std::move(result_);
  }
  const long long steps = std::llround(scenario_.horizon / h_);
  if (options_.record_series) result_.series.reserve(static_cast<std::size_t>(std::min(steps, Scenario::kMaxSeriesSteps)));
  for (long long k = 0; k < steps; ++k) {
    const double t1 = static_cast<double>(k + 1) * h_;
    if (!PlanPeriod(k) || !StepAndMeasure(t1)) break;
    AccumulatePeriod(t1);
    RecordSeriesRow(t1);
    if (!WithinBudget(k, t1)) break;
  }
  Finish();
  return std::move(result_);
}

}  // namespace dasr
