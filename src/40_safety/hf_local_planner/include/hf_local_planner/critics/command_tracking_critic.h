// Command tracking: closeness to the nominal command (w_velocity) and to the current velocity
// (w_smoothness), both normalised by the dynamic window.
#pragma once

#include "hf_local_planner/critics/trajectory_critic.h"
#include "hf_local_planner/params.h"
#include "hf_local_planner/types.h"

namespace hf_local_planner {

class CommandTrackingCritic : public TrajectoryCritic {
 public:
  explicit CommandTrackingCritic(const PlannerParams& params) : p_(params) {}
  const char* name() const override { return "command_tracking"; }
  void setTarget(const Command& nominal, const Window& window, const RobotState& s);
  // Window-normalised distance of (v, omega) from the nominal command.
  double deviation(double v, double omega) const;
  bool score(const Trajectory& traj, double* score) const override;

 private:
  const PlannerParams& p_;
  Command nominal_{0, 0}, current_{0, 0};
  double wv_ = 1, ww_ = 1;
};

}  // namespace hf_local_planner
