// S1's control loop without the run's bookkeeping (measure, plan, plant step), for benchmarks that
// time a step or sample what the planner meets along the path; on the kinematic plant (RK4 of eq. 6)
// or the dynamic one (MuJoCo, S1 with the default servos).
#pragma once

#include <memory>

#include "path/line_slerp_path.h"
#include "planner/planner.h"
#include "plant/plant.h"
#include "scenario/run_scenario.h"
#include "scenario/scenario_file.h"

namespace dasr_bench {

class S1Loop {
 public:
  explicit S1Loop(dasr::PlantModel model = dasr::PlantModel::kKinematic)
      : s1_(dasr::LoadScenario("S1")), planner_(*s1_.robot, s1_.planner), ws_(*s1_.robot) {
    s1_.plant.model = model;
    dasr::Kinematics kin(*s1_.robot);
    dasr::ComputeKinematics(*s1_.robot, s1_.initial, &kin);
    Eigen::Vector3d p_goal;
    Eigen::Quaterniond q_goal;
    dasr::ResolveGoal(s1_, &p_goal, &q_goal);
    path_ = std::make_unique<dasr::LineSlerpPath>(kin.p_NE, Eigen::Quaterniond(kin.R_NE), p_goal, q_goal,
                                                  s1_.path_duration);
    input_.desired_base.p_NX = s1_.initial.p_NC0;
    input_.desired_base.q_NX = s1_.initial.q_NB;
    Restart();
  }

  const dasr::Scenario& scenario() const { return s1_; }
  const dasr::Plant& plant() const { return *plant_; }
  /// A fresh plant at S1's initial state.
  void Restart() { plant_ = dasr::MakePlant(*s1_.robot, s1_.plant, s1_.initial, s1_.initial_momentum); }

  /// Plans at the current state (the planner reads the plant's kinematics, as RunScenario does with
  /// one robot); the plant is not stepped yet.
  const dasr::PlannerCommand& Plan() {
    plant_->Measure(&measured_);
    planner_.Observe(measured_.state, plant_->kinematics(), &ws_);
    input_.measured = &measured_.state;
    input_.p_NE = measured_.p_NE;
    input_.q_NE = measured_.q_NE;
    input_.F = plant_->momentum();
    input_.desired_ee = path_->At(plant_->time());
    return planner_.Plan(input_, &ws_);
  }
  /// Holds `cmd`'s rates over one control period.
  void Step(const dasr::PlannerCommand& cmd) {
    plant_->Step(cmd.theta_dot_a, cmd.theta_dot_b, cmd.wheel_speeds, s1_.control_period);
  }

 private:
  dasr::Scenario s1_;
  std::unique_ptr<dasr::LineSlerpPath> path_;
  dasr::Planner planner_;
  dasr::PlannerWorkspace ws_;
  std::unique_ptr<dasr::Plant> plant_;
  dasr::PlantMeasurement measured_;
  dasr::PlannerInput input_;
};

}  // namespace dasr_bench
