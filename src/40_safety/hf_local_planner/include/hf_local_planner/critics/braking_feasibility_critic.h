// Braking feasibility (SAFER's admissibility): the robot must be able to stop, at its limits, before the
// first contact of the rollout; and a direction of motion the emergency stop would veto is out.
#pragma once

#include "hf_local_planner/critics/trajectory_critic.h"

namespace hf_local_planner {

class BrakingFeasibilityCritic : public TrajectoryCritic {
 public:
  const char* name() const override { return "braking_feasibility"; }
  // Inside the margin: the directions of motion the e-stop would veto this cycle (the e-stop would zero
  // the chosen command, omega too, every cycle and the robot would never turn away).
  void setBlockedDirections(bool forward, bool reverse) {
    forward_ = forward;
    reverse_ = reverse;
  }
  // The stopping arc (ramp + braking) ends before the first contact.
  static bool canStop(const Trajectory& traj) { return traj.contact_arc >= traj.stop_arc; }
  bool score(const Trajectory& traj, double* score) const override;

 private:
  bool forward_ = false, reverse_ = false;
};

}  // namespace hf_local_planner
