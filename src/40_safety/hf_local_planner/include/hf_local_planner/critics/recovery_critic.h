// Recovery inside the margin: the dip of recovery_eps the collision check allows is for moving along an
// obstacle, not toward it, so the rollout must end no closer than now (prevents creeping into the
// obstacle cycle by cycle); the clearance it gains by the horizon scores (w_recovery).
#pragma once

#include "hf_local_planner/critics/trajectory_critic.h"
#include "hf_local_planner/params.h"

namespace hf_local_planner {

class RecoveryCritic : public TrajectoryCritic {
 public:
  explicit RecoveryCritic(const PlannerParams& params) : p_(params) {}
  const char* name() const override { return "recovery"; }
  // A recovering rollout that moves ends no closer than now (within the ripple of sampled surfaces).
  static bool endsNoCloser(const Trajectory& traj);
  bool score(const Trajectory& traj, double* score) const override;

 private:
  const PlannerParams& p_;
};

}  // namespace hf_local_planner
