// Centring in a gap (speed-scaled margin only): a rollout through a door narrower than the full margin
// allows has a negative clearance above it, which the clearance critic scores as 0 for every rollout;
// this critic scores the rollout's smallest footprint clearance between safety_margin_min and
// safety_margin (w_centring), so of the admissible ways through a gap the one through its middle wins.
#pragma once

#include "hf_local_planner/critics/trajectory_critic.h"
#include "hf_local_planner/params.h"

namespace hf_local_planner {

class CentringCritic : public TrajectoryCritic {
 public:
  explicit CentringCritic(const PlannerParams& params) : p_(params) {}
  const char* name() const override { return "centring"; }
  // The term in [0, 1] before w_centring: 0 at safety_margin_min (or closer), 1 at safety_margin (or farther).
  double centring(const Trajectory& traj) const;
  bool score(const Trajectory& traj, double* score) const override;

 private:
  const PlannerParams& p_;
};

}  // namespace hf_local_planner
