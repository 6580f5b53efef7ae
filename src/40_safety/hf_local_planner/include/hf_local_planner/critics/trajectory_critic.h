// The interface of the planner's critics (as dwa_local_planner's base_local_planner::TrajectoryCostFunction):
// each critic looks at one rolled-out trajectory and either vetoes it or adds its terms to the score.
// A critic gets what it needs for the cycle through its own setter before the rollouts are scored.
#pragma once

#include "hf_local_planner/trajectory.h"

namespace hf_local_planner {

class TrajectoryCritic {
 public:
  virtual ~TrajectoryCritic() = default;
  virtual const char* name() const = 0;
  // Adds this critic's terms to *score (higher is better); false vetoes the trajectory (not admissible,
  // *score is then meaningless). The Planner asks its critics in a fixed order, so the sum is reproducible.
  virtual bool score(const Trajectory& traj, double* score) const = 0;
};

}  // namespace hf_local_planner
