#include "hf_local_planner/critics/centring_critic.h"

#include "hf_local_planner/types.h"

namespace hf_local_planner {

double CentringCritic::centring(const Trajectory& traj) const {
  const double band = p_.safety_margin - p_.safety_margin_min;
  if (!p_.speedScaledMargin() || !(band > 1e-9)) return 1.0;
  // min_clearance is counted from the full margin: footprint clearance = min_clearance + safety_margin
  return clamp((traj.min_clearance + p_.safety_margin - p_.safety_margin_min) / band, 0.0, 1.0);
}

bool CentringCritic::score(const Trajectory& traj, double* score) const {
  // a constant margin leaves nothing between the two (and the score's bits as they were)
  if (p_.w_centring > 0 && p_.speedScaledMargin()) *score += p_.w_centring * centring(traj);
  return true;
}

}  // namespace hf_local_planner
