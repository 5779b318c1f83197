// One kinematics + momentum-map evaluation of the paper robot, and the base velocity of eq. (6).
// Run: build/release/dasr_bench --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include "robot/kinematics.h"
#include "robot/momentum.h"
#include "robot/robot_file.h"

namespace {

void BM_KinematicsAndMomentumMap(benchmark::State& bench) {
  const dasr::Robot robot = dasr::DefaultRobot();
  dasr::RobotState state = dasr::RobotState::Initial(robot);
  dasr::Kinematics kin(robot);
  for (auto _ : bench) {
    state.theta_a[0] += 1e-9;  // a different state each time, so nothing is hoisted
    benchmark::DoNotOptimize(dasr::ComputeKinematics(robot, state, &kin).I_Scm_N_inverse);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_KinematicsAndMomentumMap)->Unit(benchmark::kMicrosecond);

void BM_KinematicsAndBaseVelocity(benchmark::State& bench) {
  const dasr::Robot robot = dasr::DefaultRobot();
  dasr::RobotState state = dasr::RobotState::Initial(robot);
  dasr::Kinematics kin(robot);
  dasr::RobotVelocity velocity = dasr::RobotVelocity::Zero(robot);
  velocity.theta_dot_a.setConstant(0.1);
  velocity.theta_dot_b.setConstant(-0.1);
  const dasr::Vector6d F = dasr::Vector6d::Zero();
  for (auto _ : bench) {
    state.theta_a[0] += 1e-9;
    dasr::ComputeKinematics(robot, state, &kin);
    benchmark::DoNotOptimize(dasr::BaseVelocity(kin, F, velocity));
  }
}
BENCHMARK(BM_KinematicsAndBaseVelocity)->Unit(benchmark::kMicrosecond);

}  // namespace
