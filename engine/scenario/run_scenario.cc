#include "scenario/run_scenario.h"

#include <chrono>
#include <limits>
#include <cmath>
#include <fmt/format.h>
#include <numbers>

#include "common/input_error.h"
#include "math/mrp.h"
#include "path/line_slerp_path.h"
#include "path/singular_crossing.h"
#include "robot/momentum.h"

namespace dasr {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;
constexpr double kDivergedPosition = 1e3;  // [m]: an error this large is divergence, not tracking

// Rotation vector [deg] of the MRP sigma: 4 atan|sigma| sigma/|sigma|.
Eigen::Vector3d RotationVectorDeg(const Eigen::Vector3d& sigma) {
  const double n = sigma.norm();
  if (n == 0.0) return Eigen::Vector3d::Zero();
  return (MrpAngle(sigma) * kRadToDeg / n) * sigma;
}

// The base-hold bookkeeping of ERRATA P1: the first interval after `start` in which the base stays
// within tolerance, and what ended it.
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

// Least-squares slope of ln y over a window of samples, kept as running sums.
struct LogSlope {
  double n = 0, st = 0, sy = 0, stt = 0, sty = 0;
  void Reset() { *this = LogSlope{}; }
  void Add(double t, double y) {
    if (!(y > 0)) return;
    const double l = std::log(y);
    n += 1, st += t, sy += l, stt += t * t, sty += t * l;
  }
  /// Minus the slope (a decay rate), or NaN with fewer than 10 samples.
  double Rate() const {
    if (n < 10) return std::numeric_limits<double>::quiet_NaN();
    return -(n * sty - st * sy) / (n * stt - st * st);
  }
};

constexpr double kRateWindowDelay = 0.1, kRateWindowLength = 0.5;  // [s]

}  // namespace

const char* ToString(RunOutcome outcome) {
  switch (outcome) {
    case RunOutcome::kCompleted: return "completed";
    case RunOutcome::kNumericalFailure: return "numerical_failure";
    case RunOutcome::kTimedOut: return "timed_out";
  }
  return "?";
}

std::string ScenarioResult::Brief() const {
  const ScenarioMetrics& m = metrics;
  std::string singular = "none";
  if (m.singular_interval_s) singular = fmt::format("[{:.3f}, {:.3f}] s", m.singular_interval_s->first, m.singular_interval_s->second);
  return fmt::format(
      "{} {}: max/final end-effector error {:.4e} / {:.4e} m, {:.4f} / {:.4e} deg; singular {}; base max {:.3e} m, "
      "{:.4f} deg; momentum residual {:.2e}{}",
      planner, ToString(outcome), m.max_position_error_m, m.final_position_error_m, m.max_attitude_error_deg,
      m.final_attitude_error_deg, singular, m.max_base_position_error_m, m.max_base_attitude_error_deg,
      m.momentum_residual, message.empty() ? "" : " (" + message + ")");
}

void ResolveGoal(const Scenario& scenario, Eigen::Vector3d* p_NE, Eigen::Quaterniond* q_NE) {
  const PathGoal& goal = scenario.goal;
  if (!goal.from_joints) {
    *p_NE = goal.p_NE;
    *q_NE = goal.q_NE.normalized();
    return;
  }
  RobotState at_goal = scenario.initial;
  const auto family = static_cast<SingularFamily>(std::lround(goal.crossing_family));
  at_goal.theta_a = CrossingGoalJoints(*scenario.robot, scenario.initial, goal.mission_arm_joints, family, goal.crossing_offset);
  Kinematics kin(*scenario.robot);
  ComputeKinematics(*scenario.robot, at_goal, &kin);
  *p_NE = kin.p_NE;
  // q_goal = q(theta_goal) (x) Rot(axis_E, angle): a turn about the end-effector's own axis.
  *q_NE = (Eigen::Quaterniond(kin.R_NE) * Eigen::Quaterniond(Eigen::AngleAxisd(goal.turn_angle, goal.turn_axis_E)))
              .normalized();
}

ScenarioResult RunScenario(const Scenario& scenario, const RunOptions& options) {
  std::string why;
  if (!scenario.IsValid(&why)) throw InputError(scenario.source + ": " + why);
  const auto wall_start = std::chrono::steady_clock::now();
  const Robot& model = *scenario.robot;
  const double h = scenario.control_period;
  const long long steps = std::llround(scenario.horizon / h);

  // Desired paths: the end-effector from its initial pose (planner's model) to the goal; the base held.
  Kinematics initial_kin(model);
  ComputeKinematics(model, scenario.initial, &initial_kin);
  Eigen::Vector3d p_goal;
  Eigen::Quaterniond q_goal;
  ResolveGoal(scenario, &p_goal, &q_goal);
  const LineSlerpPath path(initial_kin.p_NE, Eigen::Quaterniond(initial_kin.R_NE), p_goal, q_goal,
                           scenario.path_duration);
  PoseAndTwist desired_base;
  desired_base.p_NX = scenario.initial.p_NC0;
  desired_base.q_NX = scenario.initial.q_NB.normalized();

  Plant plant(*scenario.plant_robot, scenario.plant, scenario.initial, scenario.initial_momentum);
  const Planner planner(model, scenario.planner);
  PlannerWorkspace ws(model);
  PlantMeasurement measured;
  PlannerInput input;
  input.desired_base = desired_base;
  input.period = h;
  Vector6d F_hat = Vector6d::Zero();
  const double filter_gain = 1.0 - std::exp(-h / scenario.momentum_filter_time_constant);
  RobotVelocity commanded = RobotVelocity::Zero(model);

  const bool shared_kinematics = scenario.robot == scenario.plant_robot && scenario.plant.base_position_noise == 0.0 &&
                                 scenario.plant.base_attitude_noise == 0.0;
  double last_pulse_end = 0.0;
  for (const Disturbance& d : scenario.plant.disturbances) last_pulse_end = std::max(last_pulse_end, d.start + d.duration);
  HoldTracker hold;
  hold.start = last_pulse_end;
  LogSlope ee_p, ee_q, base_p, base_q;
  double ee_window = kRateWindowDelay;  // moves past every period spent in the singular region
  const double base_window = scenario.plant.disturbances.empty() ? std::numeric_limits<double>::infinity()
                                                                 : last_pulse_end + kRateWindowDelay;

  ScenarioResult result;
  result.planner = scenario.planner.name;
  ScenarioMetrics& m = result.metrics;
  m.min_sigma_Jm = m.min_sigma_JTwb = std::numeric_limits<double>::infinity();
  if (options.record_series) result.series.reserve(static_cast<std::size_t>(steps));
  auto fail = [&result](RunOutcome outcome, std::string message) {
    result.outcome = outcome;
    result.message = std::move(message);
  };

  for (long long k = 0; k < steps; ++k) {
    const double t = static_cast<double>(k) * h;
    plant.Measure(&measured);
    // With the planner's model equal to the plant's robot and an exact base measurement, the planner's
    // kinematics are the plant's: reuse them rather than compute them twice.
    const Kinematics& kin = shared_kinematics ? planner.Observe(measured.state, plant.kinematics(), &ws)
                                              : planner.Observe(measured.state, &ws);
    if (scenario.momentum == MomentumKnowledge::kExact) {
      input.F = plant.momentum();
    } else {
      if (k > 0) {  // F_meas from the previous period's measured V0 and commanded rates (REFERENCE.md S2)
        commanded.V0 = measured.V0;
        F_hat += (MomentumFromMap(kin, commanded) - F_hat) * filter_gain;
      }
      input.F = F_hat;
    }
    input.measured = &measured.state;
    input.p_NE = measured.p_NE;
    input.q_NE = measured.q_NE;
    input.desired_ee = path.At(t);
    const PlannerCommand& cmd = planner.Plan(input, &ws);
    commanded.theta_dot_a = cmd.theta_dot_a;
    commanded.theta_dot_b = cmd.theta_dot_b;
    commanded.wheel_speeds = cmd.wheel_speeds;

    const bool singular = cmd.mission.sigma_min < scenario.planner.xi;
    if (singular) {
      ee_window = t + kRateWindowDelay;
      ee_p.Reset();
      ee_q.Reset();
      if (!m.singular_interval_s) m.singular_interval_s = std::make_pair(t, t);
      m.singular_interval_s->second = t;
      m.singular_time_s += h;
    }
    m.min_sigma_Jm = std::min(m.min_sigma_Jm, cmd.mission.sigma_min);
    m.min_sigma_JTwb = std::min(m.min_sigma_JTwb, cmd.balance.sigma_min);

    if (!cmd.theta_dot_a.allFinite() || !cmd.theta_dot_b.allFinite() || !cmd.wheel_speeds.allFinite()) {
      fail(RunOutcome::kNumericalFailure, fmt::format("non-finite planner rates at t = {:.3f} s", t));
      break;
    }
    plant.Step(cmd.theta_dot_a, cmd.theta_dot_b, cmd.wheel_speeds, h);
    m.steps = k + 1;

    // Errors at the end of the period against the desired pose at that instant.
    const double t1 = static_cast<double>(k + 1) * h;
    const PoseAndTwist desired = path.At(t1);
    const Kinematics& truth = plant.kinematics();
    const Vector6d e_ee = PoseError(truth.p_NE, Eigen::Quaterniond(truth.R_NE), desired);
    const Vector6d e_base = PoseError(truth.p_NC0, plant.state().q_NB, desired_base);
    const double pos = e_ee.head<3>().norm(), att = AttitudeErrorAngle(e_ee) * kRadToDeg;
    const double base_att_rad = AttitudeErrorAngle(e_base);
    const double base_pos = e_base.head<3>().norm(), base_att = base_att_rad * kRadToDeg;
    double body_momentum = 0.0;
    const double residual = plant.MomentumResidual(&body_momentum);
    if (!std::isfinite(pos + att + base_pos + base_att + residual) || !plant.velocity().V0.allFinite()) {
      fail(RunOutcome::kNumericalFailure, fmt::format("non-finite state at t = {:.3f} s", t1));
      break;
    }
    if (plant.H0_singular()) {
      fail(RunOutcome::kNumericalFailure, fmt::format("singular H_0 at t = {:.3f} s", t1));
      break;
    }
    if (pos > kDivergedPosition || base_pos > kDivergedPosition) {
      fail(RunOutcome::kNumericalFailure, fmt::format("divergence at t = {:.3f} s (error {:.3g} m)", t1, std::max(pos, base_pos)));
      break;
    }
    m.max_position_error_m = std::max(m.max_position_error_m, pos);
    m.max_attitude_error_deg = std::max(m.max_attitude_error_deg, att);
    m.final_position_error_m = pos;
    m.final_attitude_error_deg = att;
    m.max_base_position_error_m = std::max(m.max_base_position_error_m, base_pos);
    m.max_base_attitude_error_deg = std::max(m.max_base_attitude_error_deg, base_att);
    m.momentum_residual = std::max(m.momentum_residual, residual);
    m.max_body_momentum = std::max(m.max_body_momentum, body_momentum);
    const RobotVelocity& applied = plant.velocity();
    m.peak_joint_rate_rad_s = std::max({m.peak_joint_rate_rad_s, applied.theta_dot_a.cwiseAbs().maxCoeff(),
                                        applied.theta_dot_b.cwiseAbs().maxCoeff()});
    if (applied.wheel_speeds.size() > 0) {
      m.peak_wheel_speed_rad_s = std::max(m.peak_wheel_speed_rad_s, applied.wheel_speeds.cwiseAbs().maxCoeff());
    }
    const bool within = base_pos < scenario.base_hold_position_tolerance &&
                        base_att_rad < scenario.base_hold_attitude_tolerance;
    const char* reason = cmd.balance.sigma_min < scenario.planner.xi ? "balance_arm_singular"
                         : plant.joint_rate_limited()                ? "joint_rate_limit"
                         : plant.wheel_speed_limited()               ? "wheel_speed_limit"
                                                                     : "drift";
    hold.Sample(t1, within, reason);
    if (t1 >= ee_window && t1 < ee_window + kRateWindowLength) {
      ee_p.Add(t1, e_ee.head<3>().norm());
      ee_q.Add(t1, e_ee.tail<3>().norm());
    }
    if (t1 >= base_window && t1 < base_window + kRateWindowLength) {
      base_p.Add(t1, e_base.head<3>().norm());
      base_q.Add(t1, e_base.tail<3>().norm());
    }

    if (options.record_series) {
      SeriesRow row;
      row.t = t1;
      row.ee_position_error = e_ee.head<3>();
      row.ee_rotation_error_deg = RotationVectorDeg(e_ee.tail<3>());
      row.V0 = applied.V0;
      row.base_position_error = e_base.head<3>();
      row.base_rotation_error_deg = RotationVectorDeg(e_base.tail<3>());
      row.sigma_min_Jm = cmd.mission.sigma_min;
      row.momentum_residual = residual;
      result.series.push_back(row);
    }
    if (options.max_wall_time_s > 0.0 && (k & 255) == 255) {
      const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
      if (elapsed > options.max_wall_time_s) {
        fail(RunOutcome::kTimedOut, fmt::format("wall-time budget of {:.3g} s spent at t = {:.3f} s", options.max_wall_time_s, t1));
        break;
      }
    }
  }
  m.base_hold_s = hold.hold_s;
  m.rate_ee_position = ee_p.Rate();
  m.rate_ee_attitude = ee_q.Rate();
  m.rate_base_position = base_p.Rate();
  m.rate_base_attitude = base_q.Rate();
  m.base_hold_end = hold.end;
  return result;
}

}  // namespace dasr
