#include "hf_local_planner/critics/progress_critic.h"

#include <algorithm>

namespace hf_local_planner {

void ProgressCritic::setGoal(const GoalDistance* goal, double x, double y) {
  goal_ = goal;
  d_goal0_ = goal ? (*goal)(x, y) : 0.0;
  scale_ = std::max(p_.limits.max_v, 1e-3) * p_.horizon;
}

double ProgressCritic::minGoalDistance(const Trajectory& traj, const GoalDistance& goal, double horizon) {
  double best = goal(traj.samples[0].x, traj.samples[0].y);
  // scoring looks at the horizon only (a slow rollout is extended far past it, to its stopping point)
  for (size_t i = 1; i < traj.samples.size(); ++i)
    if (traj.samples[i].t <= horizon + 1e-9) best = std::min(best, goal(traj.samples[i].x, traj.samples[i].y));
  if (!traj.contact || traj.time_to_contact >= horizon - 1e-9)
    best = std::min(best, goal(traj.horizon_x, traj.horizon_y));
  return best;
}

bool ProgressCritic::score(const Trajectory& traj, double* score) const {
  if (goal_) *score += p_.w_progress * (d_goal0_ - minGoalDistance(traj, *goal_, p_.horizon)) / scale_;
  return true;
}

}  // namespace hf_local_planner
