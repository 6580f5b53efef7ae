#include "hf_local_planner/critics/clearance_critic.h"

#include "hf_local_planner/types.h"

namespace hf_local_planner {

bool ClearanceCritic::score(const Trajectory& traj, double* score) const {
  *score += p_.w_clearance * clamp(traj.min_clearance, 0.0, p_.clearance_cap) / p_.clearance_cap;
  *score += p_.w_ttc * traj.time_to_contact / p_.horizon;
  return true;
}

}  // namespace hf_local_planner
