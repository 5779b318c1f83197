// The planner's 6x6 damped inverse of J_m (eq. 22 with ERRATA E3) on S1's own Jacobians: the
// JacobiSVD it used inside the singular region against the route through J_m^T J_m that replaces it.
// Run: build/release/dasr_bench --benchmark_filter=DampedInverse --benchmark_repetitions=5
//        --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <vector>

#include "math/damped_inverse.h"
#include "path/line_slerp_path.h"
#include "planner/planner.h"
#include "plant/plant.h"
#include "scenario/run_scenario.h"
#include "scenario/scenario_file.h"

namespace {

struct Sample {
  dasr::SmallMatrix Jm;
  dasr::SmallVector x;
};

// J_m and a right-hand side x every 10 ms of S1 between `from` and `to` [s].
std::vector<Sample> S1Samples(double from, double to) {
  const dasr::Scenario s1 = dasr::LoadScenario("S1");
  const dasr::Robot& robot = *s1.robot;
  dasr::Kinematics kin(robot);
  dasr::ComputeKinematics(robot, s1.initial, &kin);
  Eigen::Vector3d p_goal;
  Eigen::Quaterniond q_goal;
  dasr::ResolveGoal(s1, &p_goal, &q_goal);
  const dasr::LineSlerpPath path(kin.p_NE, Eigen::Quaterniond(kin.R_NE), p_goal, q_goal, s1.path_duration);
  const dasr::Planner planner(robot, s1.planner);
  dasr::PlannerWorkspace ws(robot);
  dasr::PlantMeasurement measured;
  dasr::PlannerInput input;
  input.desired_base.p_NX = s1.initial.p_NC0;
  input.desired_base.q_NX = s1.initial.q_NB;
  dasr::Plant plant(robot, s1.plant, s1.initial, s1.initial_momentum);
  std::vector<Sample> samples;
  while (plant.time() < to) {
    plant.Measure(&measured);
    planner.Observe(measured.state, plant.kinematics(), &ws);
    input.measured = &measured.state;
    input.p_NE = measured.p_NE;
    input.q_NE = measured.q_NE;
    input.F = plant.momentum();
    input.desired_ee = path.At(plant.time());
    const dasr::PlannerCommand& cmd = planner.Plan(input, &ws);
    if (plant.time() >= from && plant.steps() % 10 == 0) {
      // x = J_m times the commanded rates, a right-hand side of the size the planner meets (the cost does
      // not depend on x).
      samples.push_back({dasr::SmallMatrix(plant.kinematics().Jm), dasr::SmallMatrix(plant.kinematics().Jm) * cmd.theta_dot_a});
    }
    plant.Step(cmd.theta_dot_a, cmd.theta_dot_b, cmd.wheel_speeds, s1.control_period);
  }
  return samples;
}

const dasr::DampingOptions& S1Damping() {
  static const dasr::DampingOptions options = [] {
    const dasr::Scenario s1 = dasr::LoadScenario("S1");
    return dasr::DampingOptions{dasr::DampingSchedule::kPaperCosine, s1.planner.xi, s1.planner.lambda_m};
  }();
  return options;
}

template <dasr::DampedInverseInfo (*Apply)(const dasr::SmallMatrix&, const dasr::SmallVector&,
                                           const dasr::DampingOptions&, dasr::SmallVector*)>
void Run(benchmark::State& bench, double from, double to) {
  const std::vector<Sample> samples = S1Samples(from, to);
  const dasr::DampingOptions& options = S1Damping();
  dasr::SmallVector y;
  std::size_t i = 0, damped = 0, calls = 0;
  for (auto _ : bench) {
    const dasr::DampedInverseInfo info = Apply(samples[i].Jm, samples[i].x, options, &y);
    benchmark::DoNotOptimize(y.data());
    damped += info.damped;
    ++calls;
    i = i + 1 == samples.size() ? 0 : i + 1;
  }
  bench.counters["damped_fraction"] = static_cast<double>(damped) / static_cast<double>(calls);
}

// 5.3-6.4 s: inside S1's singular interval (sigma_min(J_m) < xi from 5.297 s to 6.472 s).
void BM_DampedInverseSvdInSingularRegion(benchmark::State& b) { Run<dasr::ApplyDampedInverseBySvd>(b, 5.3, 6.4); }
void BM_DampedInverseInSingularRegion(benchmark::State& b) { Run<dasr::ApplyDampedInverse>(b, 5.3, 6.4); }
// 0.5-1.5 s: far from it, where the LU shortcut serves.
void BM_DampedInverseFarFromSingular(benchmark::State& b) { Run<dasr::ApplyDampedInverse>(b, 0.5, 1.5); }
BENCHMARK(BM_DampedInverseSvdInSingularRegion)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DampedInverseInSingularRegion)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DampedInverseFarFromSingular)->Unit(benchmark::kMicrosecond);

}  // namespace
