#pragma once

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "robot/state.h"

namespace dasr {

/// How the mission arm's rates are solved from the commanded end-effector twist, in the shipped
/// pose-feedback planners. The balance arm and the wheels always use the paper's schedule (eq. 23
/// on J_Tw^b).
enum class MissionInverse {
  kPaperCosine,     ///< eqs. (22)-(23), ERRATA E3
  kConstantDamping, ///< Wampler (1986) DLS, lambda = lambda_m always
  kSmallestOnly,    ///< Chiaverini (1997): damping scheduled on, and applied to, the smallest sigma only
  kSdls,            ///< Buss & Kim (2005) selectively damped least squares (planner/sdls.h)
};

/// A scenario's [planner] table: the planner's name, the gains and thresholds every planner is
/// offered (the shipped ones use them all; a plug-in reads what it needs), and the planner's own
/// options ([planner.options], declared by its PlannerDefinition). Plain data; a campaign changes
/// its fields trial by trial ("planner.k_e_per_s", "planner.options.<name>").
struct PlannerOptions {
  std::string name = "pose_feedback";
  Vector6d k_e = Vector6d::Constant(2.0);  ///< end-effector gains [1/s], per axis [x y z, sigma_x..z]
  Vector6d k_0 = Vector6d::Constant(2.0);  ///< base gains [1/s]
  double xi = 0.05;                        ///< singular threshold, in J's units (REFERENCE.md); also the harness's
  double lambda_m = 0.05;                  ///< largest damping
  MissionInverse mission_inverse = MissionInverse::kPaperCosine;  ///< set by the shipped planner's name
  double sdls_gamma_max = 0.7853981633974483;  ///< SDLS clamp on one period's joint step [rad] (pi/4)
  /// Test switches that restore the paper's printed (wrong) signs of eqs. (28) / (29), ERRATA E1 / E2.
  bool printed_sign_eq28 = false;
  bool printed_sign_eq29 = false;
  /// The planner's own options, in the order its definition declares them, each with its value:
  /// the default unless [planner.options] or a campaign's dispersion set it.
  std::vector<std::pair<std::string, double>> options;

  /// The value of the planner's own option `key`; throws std::out_of_range naming it if the planner
  /// declares no such option.
  double Option(std::string_view key) const;
  /// The common fields' ranges, a known name, and every own option declared, finite and in its range.
  bool IsValid(std::string* why) const;
  /// `base` for the planner called `name`, its own options at their defaults; throws InputError if
  /// no planner of that name is registered (planner/controller.h).
  static PlannerOptions ForName(const std::string& name, const PlannerOptions& base);
  /// Every registered planner's name: the shipped ones first, then the plug-ins in registration order.
  static std::vector<std::string> Names();
  /// One line for people about the planner called `name` (`dasr list`); throws InputError if unknown.
  static std::string Describe(const std::string& name);
};

}  // namespace dasr
