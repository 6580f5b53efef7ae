#include "hf_local_planner/critics/command_tracking_critic.h"

#include <algorithm>
#include <cmath>

namespace hf_local_planner {

void CommandTrackingCritic::setTarget(const Command& nominal, const Window& W, const RobotState& s) {
  nominal_ = nominal;
  current_ = {s.v, s.omega};
  wv_ = std::max(W.v_hi - W.v_lo, 1e-6);
  ww_ = std::max(W.w_hi - W.w_lo, 1e-6);
}

double CommandTrackingCritic::deviation(double v, double omega) const {
  const double ev = (v - nominal_.v) / wv_, ew = (omega - nominal_.omega) / ww_;
  return std::sqrt(ev * ev + ew * ew);
}

bool CommandTrackingCritic::score(const Trajectory& traj, double* score) const {
  const double sv = (traj.v - current_.v) / wv_, sw = (traj.omega - current_.omega) / ww_;
  *score += p_.w_velocity * (1.0 - deviation(traj.v, traj.omega) / std::sqrt(2.0));
  *score += p_.w_smoothness * (1.0 - std::sqrt(sv * sv + sw * sw) / std::sqrt(2.0));
  return true;
}

}  // namespace hf_local_planner
