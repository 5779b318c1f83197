#pragma once

#include <algorithm>
#include <limits>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>

namespace dasr {

/// A metric that is an interval [first, last] of period starts [s]; absent when its condition never
/// held. In the ledger it is two columns, `X_start_s` and `X_end_s` for the metric `X_interval_s`.
using MetricInterval = std::optional<std::pair<double, double>>;

/// When a metric is updated: from the planner's output at the start of each period (kPlanned), from
/// the errors at the end of each period whose state is valid (kMeasured), once when the run ends (kFinished).
enum class MetricPhase { kPlanned, kMeasured, kFinished };

/// The samples the metrics read, units as their names say. Planned ones are at the period start,
/// measured ones at its end; finished ones hold the run's trackers.
struct MetricSamples {
  // kPlanned
  double t_start = 0.0;            ///< period start [s]
  bool singular = false;           ///< sigma_min(J_m) < xi at the period start
  double singular_period_s = 0.0;  ///< the period [s] when singular, else 0
  double sigma_min_Jm = 0.0;       ///< exact below xi, the lower bound 1/|J_m^-1|_F above (planner's damped inverse)
  double sigma_min_JTwb = 0.0;     ///< smallest singular value of J_Tw^b [kg m]: exact, or a lower bound not below min_sigma_JTwb so far
  // kMeasured
  double ee_position_error_m = 0.0, ee_attitude_error_deg = 0.0;
  double base_position_error_m = 0.0, base_attitude_error_deg = 0.0;
  double momentum_residual_Ns = 0.0, body_momentum_Ns = 0.0;
  double joint_rate_rad_s = 0.0;   ///< largest |applied joint rate| of both arms
  double wheel_speed_rad_s = 0.0;  ///< largest |applied wheel speed|
  double joint_rate_error_rad_s = 0.0;  ///< largest |joint rate - planner's command| at the period's end, both arms
  double torque_limited_period_s = 0.0; ///< time in the period with a motor at its torque limit (dynamic plant)
  // kFinished
  long long steps = 0;             ///< control periods whose plant step ran
  double base_hold_s = 0.0;
  std::string base_hold_end;
  double rate_ee_position_per_s = 0.0, rate_ee_attitude_per_s = 0.0;
  double rate_base_position_per_s = 0.0, rate_base_attitude_per_s = 0.0;
  // Each rate's decay window (scenario/decay_window.h) and what ended it, or why there is none.
  MetricInterval rate_ee_position_window_s, rate_ee_attitude_window_s;
  MetricInterval rate_base_position_window_s, rate_base_attitude_window_s;
  std::string rate_ee_position_window, rate_ee_attitude_window;
  std::string rate_base_position_window, rate_base_attitude_window;
};

// The one table of scenario metrics. Each entry: name (the ScenarioMetrics field, the `dasr scenario
// --json` key and the ledger column), storage type, phase, rule, the sample it reads, unit and label.
// Rules: Max (largest sample, from 0), Min (smallest, from +inf), Last (latest), Sum (of samples),
// Interval (first and last period start whose sample is true). Table order is the ledger's column
// order; the JSON object puts the counts (long long) first, after the scenario, planner and outcome.
// A std::string metric is a text column of the ledger (Ledger::Row::texts, campaign/metrics.h TextMetrics()).
// Adding a metric is one line here (and, if it needs a new sample, one MetricSamples field).
#define DASR_SCENARIO_METRICS(X)                                                                                           \
  X(max_position_error_m, double, kMeasured, Max, ee_position_error_m, "m", "largest end-effector position error")         \
  X(max_attitude_error_deg, double, kMeasured, Max, ee_attitude_error_deg, "deg", "largest end-effector attitude error")   \
  X(final_position_error_m, double, kMeasured, Last, ee_position_error_m, "m", "end-effector position error at the end")  \
  X(final_attitude_error_deg, double, kMeasured, Last, ee_attitude_error_deg, "deg",                                       \
    "end-effector attitude error at the end")                                                                              \
  X(singular_interval_s, MetricInterval, kPlanned, Interval, singular, "s",                                                \
    "first and last period start with sigma_min(J_m) < xi")                                                                \
  X(singular_time_s, double, kPlanned, Sum, singular_period_s, "s", "time with sigma_min(J_m) < xi")                       \
  X(max_base_position_error_m, double, kMeasured, Max, base_position_error_m, "m", "largest base position error")          \
  X(max_base_attitude_error_deg, double, kMeasured, Max, base_attitude_error_deg, "deg", "largest base attitude error")    \
  X(momentum_residual, double, kMeasured, Max, momentum_residual_Ns, "N s, N m s",                                         \
    "largest |momentum summed body by body - (initial + impulses)|")                                                       \
  X(max_body_momentum_Ns, double, kMeasured, Max, body_momentum_Ns, "N s", "largest |m_i v_i| of any body")                \
  X(peak_joint_rate_rad_s, double, kMeasured, Max, joint_rate_rad_s, "rad/s", "largest applied joint rate, both arms")     \
  X(peak_wheel_speed_rad_s, double, kMeasured, Max, wheel_speed_rad_s, "rad/s", "largest applied wheel speed")             \
  X(max_joint_rate_error_rad_s, double, kMeasured, Max, joint_rate_error_rad_s, "rad/s",                                   \
    "largest |joint rate - commanded rate| at a period's end, both arms")                                                  \
  X(torque_limited_s, double, kMeasured, Sum, torque_limited_period_s, "s", "time with a motor at its torque limit")      \
  X(min_sigma_Jm, double, kPlanned, Min, sigma_min_Jm, "1",                                                                \
    "smallest sigma_min(J_m) met: exact when below xi, else a lower bound 1/|J_m^-1|_F")                                   \
  X(min_sigma_JTwb, double, kPlanned, Min, sigma_min_JTwb, "kg m", "smallest sigma_min(J_Tw^b) met (exact)")               \
  X(base_hold_s, double, kFinished, Last, base_hold_s, "s", "time the base stayed within tolerance after the last pulse")  \
  X(base_hold_end, std::string, kFinished, Last, base_hold_end, "", "what ended the base hold")                            \
  X(steps, long long, kFinished, Last, steps, "1", "control periods run")                                                  \
  X(rate_ee_position_per_s, double, kFinished, Last, rate_ee_position_per_s, "1/s",                                        \
    "end-effector position decay rate in its window")                                                                      \
  X(rate_ee_attitude_per_s, double, kFinished, Last, rate_ee_attitude_per_s, "1/s",                                        \
    "end-effector attitude decay rate in its window")                                                                      \
  X(rate_base_position_per_s, double, kFinished, Last, rate_base_position_per_s, "1/s",                                    \
    "base position decay rate in its window")                                                                              \
  X(rate_base_attitude_per_s, double, kFinished, Last, rate_base_attitude_per_s, "1/s",                                    \
    "base attitude decay rate in its window")                                                                              \
  X(rate_ee_position_window_interval_s, MetricInterval, kFinished, Last, rate_ee_position_window_s, "s",                   \
    "first and last sample of the end-effector position rate's decay window")                                              \
  X(rate_ee_attitude_window_interval_s, MetricInterval, kFinished, Last, rate_ee_attitude_window_s, "s",                   \
    "first and last sample of the end-effector attitude rate's decay window")                                              \
  X(rate_base_position_window_interval_s, MetricInterval, kFinished, Last, rate_base_position_window_s, "s",               \
    "first and last sample of the base position rate's decay window")                                                      \
  X(rate_base_attitude_window_interval_s, MetricInterval, kFinished, Last, rate_base_attitude_window_s, "s",               \
    "first and last sample of the base attitude rate's decay window")                                                      \
  X(rate_ee_position_window, std::string, kFinished, Last, rate_ee_position_window, "",                                    \
    "what ended the end-effector position decay window, or why there is none")                                             \
  X(rate_ee_attitude_window, std::string, kFinished, Last, rate_ee_attitude_window, "",                                    \
    "what ended the end-effector attitude decay window, or why there is none")                                             \
  X(rate_base_position_window, std::string, kFinished, Last, rate_base_position_window, "",                                \
    "what ended the base position decay window, or why there is none")                                                     \
  X(rate_base_attitude_window, std::string, kFinished, Last, rate_base_attitude_window, "",                                \
    "what ended the base attitude decay window, or why there is none")

/// Everything `dasr scenario --json` prints and a campaign records: one field per DASR_SCENARIO_METRICS
/// entry. The rates are running estimates [1/s]: minus the least-squares slope of ln|e| over each
/// channel's decay window (scenario/decay_window.h), found from the signal after the last event that
/// excites the channel; NaN where there is no window, and rate_*_window says why (no_event, at_floor,
/// too_short) or what ended it (departure, floor, balance_arm_singular, horizon). base_hold_end is
/// one of horizon, never_held, balance_arm_singular, joint_rate_limit, torque_limit, wheel_speed_limit,
/// drift
/// (ERRATA P1).
struct ScenarioMetrics {
#define DASR_METRIC_FIELD(name, type, phase, rule, sample, unit, label) type name{};
  DASR_SCENARIO_METRICS(DASR_METRIC_FIELD)
#undef DASR_METRIC_FIELD
};

/// A table entry's description: the name, the unit for people ("" for text) and a short label.
struct MetricInfo {
  const char* name;
  const char* unit;
  const char* label;
};

/// Calls f(info, field) for every table entry in table order; field is a (const) reference to the
/// ScenarioMetrics member (double, MetricInterval, std::string or long long).
template <typename Metrics, typename F>
  requires std::is_same_v<std::remove_const_t<Metrics>, ScenarioMetrics>
void ForEachMetric(Metrics& m, F&& f) {
#define DASR_METRIC_VISIT(name, type, phase, rule, sample, unit, label) f(MetricInfo{#name, unit, label}, m.name);
  DASR_SCENARIO_METRICS(DASR_METRIC_VISIT)
#undef DASR_METRIC_VISIT
}

namespace metric_rules {
template <typename T>
void Max(const T& x, const MetricSamples&, T* m) { *m = std::max(*m, x); }
template <typename T>
void Min(const T& x, const MetricSamples&, T* m) { *m = std::min(*m, x); }
template <typename T>
void Last(const T& x, const MetricSamples&, T* m) { *m = x; }
template <typename T>
void Sum(const T& x, const MetricSamples&, T* m) { *m += x; }
inline void Interval(bool x, const MetricSamples& s, MetricInterval* m) {
  if (!x) return;
  if (!*m) *m = std::make_pair(s.t_start, s.t_start);
  (*m)->second = s.t_start;
}
// Each rule's starting value, where it is not the type's zero.
inline void StartMin(double* m) { *m = std::numeric_limits<double>::infinity(); }
template <typename T>
void StartMax(T*) {}
template <typename T>
void StartLast(T*) {}
template <typename T>
void StartSum(T*) {}
inline void StartInterval(MetricInterval*) {}
}  // namespace metric_rules

/// The metrics before the first period: every Min metric at +inf, every other one at its zero.
inline void StartMetrics(ScenarioMetrics* m) {
  *m = ScenarioMetrics{};
#define DASR_METRIC_START(name, type, phase, rule, sample, unit, label) metric_rules::Start##rule(&m->name);
  DASR_SCENARIO_METRICS(DASR_METRIC_START)
#undef DASR_METRIC_START
}

/// Applies every metric of `Phase` to its sample in `s`, by its rule. Allocation-free for the
/// per-period phases; inline, since it runs every control period.
template <MetricPhase Phase>
void AccumulateMetrics(const MetricSamples& s, ScenarioMetrics* m) {
#define DASR_METRIC_ACCUMULATE(name, type, phase, rule, sample, unit, label) \
  if constexpr (Phase == MetricPhase::phase) metric_rules::rule(s.sample, s, &m->name);
  DASR_SCENARIO_METRICS(DASR_METRIC_ACCUMULATE)
#undef DASR_METRIC_ACCUMULATE
}

/// Every metric of a trial that never ran: NaN numbers, no interval, zero counts, text "not_run".
ScenarioMetrics UnrunMetrics();

}  // namespace dasr
