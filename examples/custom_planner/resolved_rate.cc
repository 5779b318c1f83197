#include "resolved_rate.h"

#include <Eigen/Cholesky>
#include <dasr/path/pose.h>
#include <memory>
#include <stdexcept>

namespace custom {

ResolvedRate::ResolvedRate(const dasr::Robot&, const dasr::PlannerOptions& options)
    : k_e_(options.k_e), damping_(options.Option("damping")) {}

void ResolvedRate::Plan(const dasr::PlannerInput& in, dasr::PlannerCommand* out) {
  // The commanded end-effector twist [v; w] in N: the desired twist and the error's feedback.
  const dasr::Vector6d e = dasr::PoseError(in.p_NE, in.q_NE, in.desired_ee);
  dasr::Vector6d V;
  V << in.desired_ee.v_NX, in.desired_ee.w_NX;
  V -= dasr::ErrorFeedbackTwist(in.q_NE.toRotationMatrix(), e, k_e_);

  // Damped least squares on the mission arm's Jacobian (6 x n_a, in N).
  const Eigen::MatrixXd& J = in.kinematics->Jm;
  Eigen::MatrixXd A = J * J.transpose();
  A.diagonal().array() += damping_ * damping_;
  const Eigen::LDLT<Eigen::MatrixXd> solve(A);
  if (solve.info() != Eigen::Success) throw std::runtime_error("J J^T + damping^2 I is singular: set damping > 0");
  out->theta_dot_a = J.transpose() * solve.solve(V);
  out->theta_dot_b.setZero();
  out->wheel_speeds.setZero();
  out->e_ee = e;
}

dasr::PlannerDefinition ResolvedRateDefinition() {
  dasr::PlannerDefinition d;
  d.description = "resolved-rate control of the end effector by damped least squares (examples/custom_planner)";
  d.options = {{"damping", 0.01, "m", "lambda of the damped least squares", 0.0, 1.0}};
  d.make = [](const dasr::Robot& robot, const dasr::PlannerOptions& options) -> std::unique_ptr<dasr::Controller> {
    return std::make_unique<ResolvedRate>(robot, options);
  };
  return d;
}

}  // namespace custom
