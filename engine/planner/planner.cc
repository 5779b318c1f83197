#include "planner/planner.h"

#include <cassert>
#include <cmath>
#include <fmt/ranges.h>

#include "common/input_error.h"
#include "math/smallest_singular_value.h"
#include "planner/sdls.h"

// The shipped planners behind the Controller interface: ShippedPlanners() at the end.

namespace dasr {
bool PlannerOptions::IsValid(std::string* why) const {
  auto fail = [why](const std::string& message) {
    if (why != nullptr) *why = message;
    return false;
  };
  if (!k_e.allFinite() || (k_e.array() < 0.0).any()) return fail("k_e must be finite and >= 0");
  if (!k_0.allFinite() || (k_0.array() < 0.0).any()) return fail("k_0 must be finite and >= 0");
  if (!(xi > 0.0) || !std::isfinite(xi)) return fail("xi must be > 0");
  if (!(lambda_m >= 0.0) || !std::isfinite(lambda_m)) return fail("lambda_m must be >= 0");
  if (!(sdls_gamma_max > 0.0) || !std::isfinite(sdls_gamma_max)) return fail("sdls_gamma_max must be > 0");
  const PlannerDefinition* definition = nullptr;
  try {
    definition = &FindPlanner(name);
  } catch (const InputError& e) {
    return fail(e.what());
  }
  if (options.size() != definition->options.size()) {
    return fail(fmt::format("planner '{}' has {} options, not {}", name, definition->options.size(), options.size()));
  }
  for (std::size_t i = 0; i < options.size(); ++i) {
    const PlannerOptionSpec& spec = definition->options[i];
    const auto& [key, value] = options[i];
    if (key != spec.name) return fail(fmt::format("option {} of planner '{}' is '{}', not '{}'", i, name, spec.name, key));
    if (!std::isfinite(value) || value < spec.min || value > spec.max) {
      return fail(fmt::format("options.{} must be finite and in [{}, {}] (got {})", key, spec.min, spec.max, value));
    }
  }
  return true;
}

PlannerWorkspace::PlannerWorkspace(const Robot& robot) : kin(robot) {
  command.theta_dot_a = Eigen::VectorXd::Zero(robot.num_joints(ArmId::kMission));
  command.theta_dot_b = Eigen::VectorXd::Zero(robot.num_joints(ArmId::kBalance));
  command.wheel_speeds = Eigen::VectorXd::Zero(robot.num_wheels());
}

Planner::Planner(const Robot& robot, PlannerOptions options) : robot_(robot), options_(std::move(options)) {
  std::string why;
  if (!options_.IsValid(&why)) throw InputError("planner " + options_.name + ": " + why);
  const int n_w = robot_.num_wheels();
  SmallMatrix W(3, n_w);
  for (int k = 0; k < n_w; ++k) W.col(k) = robot_.params().wheels[k].spin_inertia * robot_.params().wheels[k].axis;
  wheel_inverse_B_.resize(n_w, 3);
  const DampingOptions paper{DampingSchedule::kPaperCosine, options_.xi, options_.lambda_m};
  for (int i = 0; i < 3 && n_w > 0; ++i) {  // W^# is linear: its columns are W^# e_i
    SmallVector column;
    ApplyDampedInverse(W, Eigen::Vector3d::Unit(i), paper, &column);
    wheel_inverse_B_.col(i) = column;
  }
}

const Kinematics& Planner::Observe(const RobotState& measured, PlannerWorkspace* ws) const {
  ws->observed = &ws->kin;
  return ComputeKinematics(robot_, measured, &ws->kin);
}

const Kinematics& Planner::Observe(const RobotState& measured, const Kinematics& kin, PlannerWorkspace* ws) const {
  assert(kin.p_NC0 == measured.p_NC0 || !measured.p_NC0.allFinite());
  (void)measured;
  ws->observed = &kin;
  return kin;
}

const PlannerCommand& Planner::Plan(const PlannerInput& in, PlannerWorkspace* ws, PlannerCommand* out) const {
  assert(ws->observed != nullptr);  // Observe() came first
  const Kinematics& kin = *ws->observed;
  assert(kin.p_NC0 == in.measured->p_NC0 || !in.measured->p_NC0.allFinite());  // Observe() came first
  PlannerCommand& cmd = *out;
  const DampingOptions paper{DampingSchedule::kPaperCosine, options_.xi, options_.lambda_m};

  // Base: e_0 -> 0 at k_0 (eq. 24); V0_cmd = V0_d - J_e^-1 k_0 e_0 (E1, E5).
  cmd.e_base = PoseError(kin.p_NC0, in.measured->q_NB, in.desired_base);
  Vector6d V0_desired;
  V0_desired << in.desired_base.v_NX, in.desired_base.w_NX;
  cmd.V0_cmd = V0_desired - ErrorFeedbackTwist(kin.R_NB, cmd.e_base, options_.k_0);

  // Mission arm, eq. (21)/(22): J_m theta_dot_a = V_ed - J_e^-1 k_e e_e - J_0 V0_cmd (E5: J_e^-1 J_ed V_ed = V_ed).
  cmd.e_ee = PoseError(in.p_NE, in.q_NE, in.desired_ee);
  Vector6d V_ed;
  V_ed << in.desired_ee.v_NX, in.desired_ee.w_NX;
  const Vector6d x = V_ed - ErrorFeedbackTwist(in.q_NE.toRotationMatrix(), cmd.e_ee, options_.k_e) - kin.J0 * cmd.V0_cmd;
  const SmallMatrix Jm = kin.Jm;
  SmallVector theta_dot_a;
  if (options_.mission_inverse == MissionInverse::kSdls) {
    theta_dot_a = ApplySdls(Jm, x, in.period, options_.sdls_gamma_max, &cmd.mission);
  } else {
    DampingOptions mission = paper;
    if (options_.mission_inverse == MissionInverse::kConstantDamping) mission.schedule = DampingSchedule::kConstant;
    if (options_.mission_inverse == MissionInverse::kSmallestOnly) mission.schedule = DampingSchedule::kSmallestOnly;
    cmd.mission = ApplyDampedInverse(Jm, x, mission, &theta_dot_a, &ws->mission_inverse);
  }
  cmd.theta_dot_a = theta_dot_a;

  // Balance arm, eq. (28) with ERRATA E1: theta_dot_b = (J_Tw^b)^# (P - H_0v V0_cmd - J_Tw^a theta_dot_a).
  const double sign28 = options_.printed_sign_eq28 ? -1.0 : 1.0;
  const SmallVector rhs_b = in.F.head<3>() - sign28 * (kin.H0.topRows<3>() * cmd.V0_cmd) -
                            kin.Ha.topRows<3>() * cmd.theta_dot_a;
  SmallVector theta_dot_b;
  const SmallMatrix JTwb = kin.Hb.topRows<3>();
  cmd.balance = ApplyDampedInverse(JTwb, rhs_b, paper, &theta_dot_b, &ws->balance_inverse);
  cmd.theta_dot_b = theta_dot_b;
  if (!cmd.balance.sigma_min_exact && JTwb.cols() == 3 && cmd.balance.sigma_min < ws->exact_balance_sigma_below) {
    // The Gauss-Jordan shortcut gave the bound 1/|J^-1|_F (> xi, so nothing was damped); report the true value.
    // The rates are unchanged: the bound and the true value are on the same side of xi.
    cmd.balance.sigma_min = SmallestSingularValue3(Eigen::Matrix3d(JTwb));
    cmd.balance.sigma_min_exact = true;
  }

  // Wheels, eq. (29) with ERRATA E2: w_c = (H_w^w)^# (L - H_0w V0_cmd - H_wphi^a theta_dot_a - H_wphi^b theta_dot_b).
  if (robot_.num_wheels() > 0) {
    const double sign29 = options_.printed_sign_eq29 ? -1.0 : 1.0;
    const Eigen::Vector3d rhs_w = in.F.tail<3>() - sign29 * (kin.H0.bottomRows<3>() * cmd.V0_cmd) -
                              kin.Ha.bottomRows<3>() * cmd.theta_dot_a - kin.Hb.bottomRows<3>() * cmd.theta_dot_b;
    cmd.wheel_speeds.noalias() = wheel_inverse_B_ * (kin.R_NB.transpose() * rhs_w);
  }
  return cmd;
}

namespace {

// A Planner and its workspace as one run's Controller. The input's kinematics are the planner's
// model's at the measured state (what Observe would compute), so Plan reads them in place.
class PoseFeedbackController final : public Controller {
 public:
  PoseFeedbackController(const Robot& robot, const PlannerOptions& options) : planner_(robot, options), ws_(robot) {}
  void Plan(const PlannerInput& in, PlannerCommand* out) override {
    planner_.Observe(*in.measured, *in.kinematics, &ws_);
    ws_.exact_balance_sigma_below = in.exact_balance_sigma_below;
    planner_.Plan(in, &ws_, out);
  }

 private:
  const Planner planner_;
  PlannerWorkspace ws_;
};

// The shipped planner with mission-arm inverse `inverse`; `open_loop`: with k_e = k_0 = 0.
PlannerDefinition Shipped(const char* description, MissionInverse inverse, bool open_loop = false) {
  PlannerDefinition d;
  d.description = description;
  d.make = [inverse, open_loop](const Robot& robot, const PlannerOptions& options) -> std::unique_ptr<Controller> {
    PlannerOptions o = options;
    o.mission_inverse = inverse;
    if (open_loop) {  // the stand-in for Xu et al. (ERRATA P3)
      o.k_e.setZero();
      o.k_0.setZero();
    }
    return std::make_unique<PoseFeedbackController>(robot, o);
  };
  return d;
}

}  // namespace

std::vector<std::pair<std::string, PlannerDefinition>> ShippedPlanners() {
  using M = MissionInverse;
  std::vector<std::pair<std::string, PlannerDefinition>> shipped;
  shipped.emplace_back("pose_feedback", Shipped("the paper's planner, eqs. (19)-(29) with ERRATA E1-E5: pose feedback on the end effector and the base",
                                                M::kPaperCosine));
  shipped.emplace_back("open_loop", Shipped("pose_feedback with k_e = k_0 = 0: the comparison planner, a stand-in for Xu et al. (ERRATA P3)",
                                            M::kPaperCosine, /*open_loop=*/true));
  shipped.emplace_back("dls", Shipped("mission arm with constant damping lambda_m (Wampler 1986)", M::kConstantDamping));
  shipped.emplace_back("chiaverini", Shipped("mission arm damped on its smallest singular value only, below xi (Chiaverini 1997)",
                                             M::kSmallestOnly));
  shipped.emplace_back("sdls", Shipped("mission arm by selectively damped least squares (Buss & Kim 2005), clamped per period", M::kSdls));
  return shipped;
}

}  // namespace dasr
