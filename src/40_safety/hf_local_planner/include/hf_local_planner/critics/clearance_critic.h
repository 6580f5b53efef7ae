// Clearance: the smallest clearance along the rollout (w_clearance, capped at clearance_cap) and the time
// to the first contact (w_ttc, the horizon when none).
#pragma once

#include "hf_local_planner/critics/trajectory_critic.h"
#include "hf_local_planner/params.h"

namespace hf_local_planner {

class ClearanceCritic : public TrajectoryCritic {
 public:
  explicit ClearanceCritic(const PlannerParams& params) : p_(params) {}
  const char* name() const override { return "clearance"; }
  bool score(const Trajectory& traj, double* score) const override;

 private:
  const PlannerParams& p_;
};

}  // namespace hf_local_planner
