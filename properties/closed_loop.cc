#include "properties/closed_loop.h"

#include <cmath>
#include <fmt/format.h>

#include "path/line_slerp_path.h"
#include "path/pose.h"
#include "plant/kinematic_plant.h"

namespace dasr::properties {
namespace {

Eigen::Quaterniond Turned(const Eigen::Quaterniond& q, const Eigen::Vector3d& rv) {
  const double a = rv.norm();
  return a > 0 ? (q * Eigen::Quaterniond(Eigen::AngleAxisd(a, rv / a))).normalized() : q;
}

}  // namespace

ClosedLoopTrace RunClosedLoop(const ClosedLoopCase& c) {
  const Robot robot(c.robot);
  Kinematics kin(robot);
  ComputeKinematics(robot, c.state, &kin);
  PlannerInput in;
  const Eigen::Vector3d p_start = kin.p_NE + c.ee_position_offset;
  const Eigen::Quaterniond q_start = Turned(Eigen::Quaterniond(kin.R_NE), c.ee_rotation_offset);
  const LineSlerpPath path(p_start, q_start, p_start + c.path_position_offset, Turned(q_start, c.path_rotation_offset),
                           c.path_duration);
  in.desired_ee = path.At(0.0);
  in.desired_base.p_NX = c.state.p_NC0 + c.base_position_offset;
  in.desired_base.q_NX = Turned(c.state.q_NB, c.base_rotation_offset);
  in.period = c.period;
  const Planner planner(robot, c.planner);
  PlannerWorkspace ws(robot);
  KinematicPlant plant(robot, PlantOptions{}, c.state, Vector6d::Zero());
  PlantMeasurement m;
  ClosedLoopTrace trace;
  trace.min_sigma_Jm = trace.min_sigma_JTwb = INFINITY;
  auto sample = [&](double t) {
    const Kinematics& k = plant.kinematics();
    trace.t.push_back(t);
    trace.ee_error.push_back(PoseError(k.p_NE, Eigen::Quaterniond(k.R_NE), path.At(t)).norm());
    trace.base_error.push_back(PoseError(k.p_NC0, plant.state().q_NB, in.desired_base).norm());
  };
  sample(0.0);
  const int steps = static_cast<int>(std::lround(c.duration / c.period));
  for (int n = 0; n < steps; ++n) {
    plant.Measure(&m);
    planner.Observe(m.state, plant.kinematics(), &ws);
    in.measured = &m.state;
    in.p_NE = m.p_NE;
    in.q_NE = m.q_NE;
    in.F = plant.momentum();
    in.desired_ee = path.At(n * c.period);  // read at the start of the period
    trace.max_path_speed = std::max(trace.max_path_speed, in.desired_ee.v_NX.norm() + in.desired_ee.w_NX.norm());
    const PlannerCommand& cmd = planner.Plan(in, &ws);
    trace.sigma_Jm.push_back(cmd.mission.sigma_min);
    trace.sigma_JTwb.push_back(cmd.balance.sigma_min);
    trace.min_sigma_Jm = std::min(trace.min_sigma_Jm, cmd.mission.sigma_min);
    trace.min_sigma_JTwb = std::min(trace.min_sigma_JTwb, cmd.balance.sigma_min);
    plant.Step(cmd.theta_dot_a, cmd.theta_dot_b, cmd.wheel_speeds, c.period);
    sample((n + 1) * c.period);
  }
  return trace;
}

double HoldingFloor(const ClosedLoopCase& c, const ClosedLoopTrace& trace) { return c.period * trace.max_path_speed; }

bool DecaysAtLeastAt(const std::vector<double>& t, const std::vector<double>& error, double k, double eps,
                     double delta, std::string* why) {
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double bound = error.front() * std::exp(-k * (t[i] - t.front())) * (1 + eps) + delta;
    if (!(error[i] <= bound)) {
      *why = fmt::format("|e({:.4f} s)| = {:.6e} exceeds the bound {:.6e} (|e(0)| = {:.6e}, k = {:.4f} /s)", t[i], error[i],
                         bound, error.front(), k);
      return false;
    }
  }
  return true;
}

}  // namespace dasr::properties
