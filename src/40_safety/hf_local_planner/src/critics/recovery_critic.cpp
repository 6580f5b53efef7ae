#include "hf_local_planner/critics/recovery_critic.h"

#include "hf_local_planner/types.h"

namespace hf_local_planner {
namespace {
constexpr double kRecoveryEndTol = 0.002;  // m, rollout end vs now (ripple of 5 cm sampled surfaces)
}  // namespace

bool RecoveryCritic::endsNoCloser(const Trajectory& traj) {
  return !(traj.recovering && traj.arc > 0 && traj.clearance_gain < -kRecoveryEndTol);
}

bool RecoveryCritic::score(const Trajectory& traj, double* score) const {
  if (!endsNoCloser(traj)) return false;
  if (traj.recovering) *score += p_.w_recovery * clamp(traj.horizon_gain, 0.0, p_.clearance_cap) / p_.clearance_cap;
  return true;
}

}  // namespace hf_local_planner
