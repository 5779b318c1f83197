// One control step (measure + plan + plant step) on S1, and a whole 20-s S1 run at 1 kHz.
// Run: build/release/dasr_bench --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include "path/line_slerp_path.h"
#include "planner/planner.h"
#include "plant/plant.h"
#include "scenario/run_scenario.h"
#include "scenario/scenario_file.h"

namespace {

// Steps S1's loop without the run's bookkeeping; `start` picks where on the path (5.9 s: inside
// the singular region, where the SVD runs; 1 s: far from it, where the LU shortcut serves).
void ControlStep(benchmark::State& bench, double start) {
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
  // Bring the plant to `start` once, then time steps from there (restarting when the path ends).
  auto fresh = [&]() {
    auto plant = std::make_unique<dasr::Plant>(robot, s1.plant, s1.initial, s1.initial_momentum);
    return plant;
  };
  auto plant = fresh();
  auto step = [&](dasr::Plant* p) {
    p->Measure(&measured);
    planner.Observe(measured.state, p->kinematics(), &ws);  // as RunScenario does with one robot
    input.measured = &measured.state;
    input.p_NE = measured.p_NE;
    input.q_NE = measured.q_NE;
    input.F = p->momentum();
    input.desired_ee = path.At(p->time());
    const dasr::PlannerCommand& cmd = planner.Plan(input, &ws);
    p->Step(cmd.theta_dot_a, cmd.theta_dot_b, cmd.wheel_speeds, s1.control_period);
  };
  while (plant->time() < start) step(plant.get());
  const std::int64_t start_steps = plant->steps();
  for (auto _ : bench) {
    step(plant.get());
    if (plant->steps() > start_steps + 200) {  // stay in the same stretch of the path
      bench.PauseTiming();
      plant = fresh();
      while (plant->time() < start) step(plant.get());
      bench.ResumeTiming();
    }
  }
}

void BM_S1ControlStepFarFromSingular(benchmark::State& bench) { ControlStep(bench, 1.0); }
void BM_S1ControlStepInSingularRegion(benchmark::State& bench) { ControlStep(bench, 5.9); }
BENCHMARK(BM_S1ControlStepFarFromSingular)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_S1ControlStepInSingularRegion)->Unit(benchmark::kMicrosecond);

void BM_S1WholeRun(benchmark::State& bench) {
  const dasr::Scenario s1 = dasr::LoadScenario("S1");
  for (auto _ : bench) benchmark::DoNotOptimize(dasr::RunScenario(s1).metrics.max_position_error_m);
}
BENCHMARK(BM_S1WholeRun)->Unit(benchmark::kMillisecond);

}  // namespace
