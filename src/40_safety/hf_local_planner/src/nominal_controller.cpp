#include "hf_local_planner/nominal_controller.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace hf_local_planner {

bool NominalController::desiredCommand(const RobotState& s, const Request& r, Command* cmd, std::string* why) const {
  const Limits& L = p_.limits;
  char buf[160];
  if (r.kind == Request::VELOCITY) {
    if (!std::isfinite(r.v) || !std::isfinite(r.omega) || std::fabs(r.v) > p_.max_request ||
        std::fabs(r.omega) > p_.max_request) {
      std::snprintf(buf, sizeof(buf), "rejected velocity request (v=%g, omega=%g): non-finite or above max_request",
                    r.v, r.omega);
      *why = buf;
      return false;
    }
    cmd->v = clamp(r.v, L.min_v, L.max_v);
    cmd->omega = clamp(r.omega, -L.max_omega, L.max_omega);
    return true;
  }
  if (r.kind == Request::GOAL) {
    if (!std::isfinite(r.x) || !std::isfinite(r.y) || std::fabs(r.x) > 1e6 || std::fabs(r.y) > 1e6 ||
        std::isinf(r.yaw)) {
      std::snprintf(buf, sizeof(buf), "rejected goal (x=%g, y=%g, yaw=%g): non-finite or absurd", r.x, r.y, r.yaw);
      *why = buf;
      return false;
    }
    const double dx = r.x - s.x, dy = r.y - s.y, d = std::hypot(dx, dy);
    if (d <= p_.goal_tolerance) {
      cmd->v = 0;
      const double yaw_err = std::isnan(r.yaw) ? 0.0 : wrapAngle(r.yaw - s.yaw);
      cmd->omega =
          std::fabs(yaw_err) > p_.yaw_tolerance ? clamp(p_.goal_k_omega * yaw_err, -L.max_omega, L.max_omega) : 0.0;
      return true;
    }
    *cmd = goalController(s, r.x, r.y, d);
    return true;
  }
  *why = "no request";
  return false;
}

Command NominalController::goalController(const RobotState& s, double tx, double ty, double remaining) const {
  const Limits& L = p_.limits;
  const double alpha = wrapAngle(std::atan2(ty - s.y, tx - s.x) - s.yaw);
  const double rem = std::max(0.0, remaining - p_.goal_tolerance);
  double vd = std::min({p_.goal_k_v * rem, std::sqrt(2.0 * p_.goal_decel * rem), L.max_v, p_.goal_max_v});
  vd *= std::max(0.0, std::cos(alpha));
  return {clamp(vd, 0.0, L.max_v), clamp(p_.goal_k_omega * alpha, -L.max_omega, L.max_omega)};
}

Command NominalController::faceToward(const RobotState& s, double tx, double ty) const {
  const double a = wrapAngle(std::atan2(ty - s.y, tx - s.x) - s.yaw);
  return {0.0, clamp(p_.goal_k_omega * a, -p_.limits.max_omega, p_.limits.max_omega)};
}

}  // namespace hf_local_planner
