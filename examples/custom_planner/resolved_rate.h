#pragma once

#include <dasr/planner/controller.h>

namespace custom {

/// A resolved-rate controller: the end effector's error is fed back at the gains k_e
/// (ė = -k_e e), and the mission arm's rates solve the commanded twist by damped least squares,
/// theta_dot_a = J_m^T (J_m J_m^T + lambda^2 I)^-1 V, with lambda the option "damping". It leaves
/// the balance arm and the wheels still: it ignores the base's reaction, which the harness's
/// base metrics then show.
class ResolvedRate final : public dasr::Controller {
 public:
  ResolvedRate(const dasr::Robot& robot, const dasr::PlannerOptions& options);
  void Plan(const dasr::PlannerInput& in, dasr::PlannerCommand* out) override;

 private:
  dasr::Vector6d k_e_;  // [1/s]
  double damping_;      // lambda [m, rad]
};

/// Its registration: the description and the one option, "damping".
dasr::PlannerDefinition ResolvedRateDefinition();

}  // namespace custom
