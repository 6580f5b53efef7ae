#include "hf_local_planner/emergency_stop.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace hf_local_planner {
// The swept corridor of one check, in the frame of the direction of motion.
struct EmergencyStop::Corridor {
  double x, y, hx, hy;  // robot position and direction of motion
  double cos_half, rf, ring, ahead;
  double kappa, R;      // curvature (left positive) and radius of the arc
  bool arc;
};

// inline: once per obstacle point and check (the e-stop runs up to three times a cycle over every point)
inline bool EmergencyStop::hits(const Corridor& c, const Point2& q, const WalkingPeople* walking,
                                std::string* why) const {
  const double rx = q.x - c.x, ry = q.y - c.y;
  const double fwd = rx * c.hx + ry * c.hy;
  if (fwd <= 0 || fwd > c.ahead) return false;
  const double d2 = rx * rx + ry * ry;
  const double left = -rx * c.hy + ry * c.hx;
  const bool in_ring = d2 < c.ring * c.ring && fwd >= std::sqrt(d2) * c.cos_half - 1e-12;
  double lat = std::fabs(left), along_path = fwd;
  if (c.arc) {
    const double b = c.kappa > 0 ? left : -left;  // toward the centre of the turn
    lat = std::fabs(std::hypot(fwd, b - c.R) - c.R);
    along_path = c.R * std::atan2(fwd, c.R - b);  // arc length to the point's foot on the path (fwd > 0)
  }
  // a walking person's point ahead is credited the distance they cover while braking at
  // people_predict_decel in the direction of motion; the ring (stop_distance) is never credited
  double credit = 0;
  if (walking)
    for (const auto& m : walking->discs()) {
      if (std::hypot(q.x - m.x, q.y - m.y) > m.radius + 1e-9) continue;
      const double along = m.speed * (m.ux * c.hx + m.uy * c.hy);
      if (along > 0) credit = std::max(credit, 0.5 * along * along / p_.people_predict_decel);
    }
  // Without the planner (passthrough: the "w/o path planning" ablation) nothing guarantees that the
  // next command keeps turning away from what lies straight ahead, so the straight corridor counts too.
  const bool straight =
      c.arc && p_.mode == PlannerMode::PASSTHROUGH && std::fabs(left) < c.rf && fwd + credit < c.ahead;
  const bool in_corridor = (lat < c.rf && along_path + credit < c.ahead) || straight;
  if (!(in_ring || in_corridor)) return false;
  *why = formatReason("emergency stop: obstacle %.3f m from the footprint in the direction of motion", std::sqrt(d2) - c.rf);
  if (credit > 0) *why += formatReason(" (a walking person's: %.2f m credited)", credit);
  return true;
}

bool EmergencyStop::check(const RobotState& s, double v_out, double omega_out, const std::vector<Point2>& obstacles,
                          const WalkingPeople* walking, std::string* why) const {
  double dir = 0, v = 0, w = 0;
  if (std::fabs(v_out) > 1e-6) {
    dir = v_out > 0 ? 1 : -1;
    v = v_out;
    w = omega_out;
  } else if (std::fabs(s.v) > 1e-3) {
    dir = s.v > 0 ? 1 : -1;
    v = s.v;
    w = s.omega;
  }
  if (dir == 0) return false;  // rotating in place: a circular footprint sweeps nothing new
  Corridor c;
  c.x = s.x;
  c.y = s.y;
  c.hx = dir * std::cos(s.yaw);
  c.hy = dir * std::sin(s.yaw);
  c.cos_half = std::cos(p_.estop_half_angle);
  c.rf = p_.footprint_radius;
  // With a speed-scaled margin the ring shrinks by the margin's factor, so that it stays inside what the
  // planner keeps (stop_distance < safety_margin at speed) and a slow robot may pass a door jamb the
  // planner lets it pass; at crawl speed a few cm stop it (the braking distance is below a millimetre).
  double ring_scale = 1.0;
  if (p_.speedScaledMargin())
    ring_scale = p_.marginAt(std::max(std::fabs(s.v), std::fabs(v_out))) / p_.safety_margin;
  c.ring = c.rf + p_.stop_distance * ring_scale;
  // the arc: braking keeps the curvature, as the planner's rollouts assume, and the planner only chooses
  // arcs it can brake on; a wall straight ahead that the arc turns away from is no reason to stop
  c.ahead = c.ring;
  if (p_.estop_braking) {
    const double speed = std::max(std::fabs(s.v), std::fabs(v_out));
    c.ahead += speed * p_.control_period + 0.5 * speed * speed / p_.limits.max_dec;
  }
  c.kappa = w / std::fabs(v);
  c.arc = std::fabs(c.kappa) > 1e-3;
  c.R = c.arc ? 1.0 / std::fabs(c.kappa) : kInf;
  for (const auto& q : obstacles)
    if (hits(c, q, walking, why)) return true;
  return false;
}

}  // namespace hf_local_planner
