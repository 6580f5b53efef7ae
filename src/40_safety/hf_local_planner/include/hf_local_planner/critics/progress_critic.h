// Goal / navigation progress (goal mode): how much closer to the goal (along the navigation function when
// one is active) the rollout gets within the horizon (w_progress, normalised by max_v * horizon).
#pragma once

#include <memory>

#include "hf_local_planner/critics/trajectory_critic.h"
#include "hf_local_planner/navigation_function.h"
#include "hf_local_planner/params.h"
#include "hf_local_planner/types.h"

namespace hf_local_planner {

class ProgressCritic : public TrajectoryCritic {
 public:
  explicit ProgressCritic(const PlannerParams& params) : p_(params) {}
  const char* name() const override { return "progress"; }
  // The goal of this cycle (null: none, the critic adds nothing) and where the robot stands now.
  void setGoal(const GoalDistance* goal, double x, double y);
  // The smallest distance to the goal the rollout reaches within the horizon (checked part only).
  static double minGoalDistance(const Trajectory& traj, const GoalDistance& goal, double horizon);
  bool score(const Trajectory& traj, double* score) const override;

 private:
  const PlannerParams& p_;
  const GoalDistance* goal_ = nullptr;
  double d_goal0_ = 0, scale_ = 1;
};

}  // namespace hf_local_planner
