#include "hf_local_planner/critics/braking_feasibility_critic.h"

namespace hf_local_planner {

bool BrakingFeasibilityCritic::score(const Trajectory& traj, double* /*score*/) const {
  if ((traj.v > 1e-6 && forward_) || (traj.v < -1e-6 && reverse_)) return false;
  return canStop(traj);
}

}  // namespace hf_local_planner
