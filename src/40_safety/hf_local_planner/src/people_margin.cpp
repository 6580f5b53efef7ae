#include "hf_local_planner/people_margin.h"

#include <algorithm>
#include <cmath>

namespace hf_local_planner {

void PeopleMargin::prepare(double now, const PeopleTracker& people, const LocalObstacles& obstacles,
                           const WalkingPeople& walking) {
  discs_.clear();
  if (!p_.speedScaledMargin() || people.centres().empty() || !people.fresh(now) ||
      !obstacles.valid())
    return;
  const double r2 = p_.people_motion_radius * p_.people_motion_radius;
  for (const auto& c : people.centres()) {
    bool walks = false;
    if (walking.active())
      for (const auto& m : walking.discs()) walks = walks || std::hypot(c.x - m.x, c.y - m.y) <= p_.people_motion_radius;
    if (walks) continue;
    double best = -1.0;
    for (const auto& q : obstacles.points()) {
      const double dx = q.x - c.x, dy = q.y - c.y, d2 = dx * dx + dy * dy;
      if (d2 <= r2) best = std::max(best, d2);
    }
    if (best >= 0) discs_.push_back({c.x, c.y, std::sqrt(best)});  // no points: nothing the robot can meet
  }
}

double PeopleMargin::distance(double x, double y) const {
  double best = kInf;
  for (const auto& d : discs_) best = std::min(best, std::hypot(x - d.x, y - d.y) - d.radius);
  return best;
}

double PeopleMargin::segmentDistance(double ax, double ay, double bx, double by) const {
  double best = kInf;
  const double sx = bx - ax, sy = by - ay, l2 = sx * sx + sy * sy;
  for (const auto& d : discs_) {
    const double u = l2 > 0 ? clamp(((d.x - ax) * sx + (d.y - ay) * sy) / l2, 0.0, 1.0) : 0.0;
    best = std::min(best, std::hypot(ax + u * sx - d.x, ay + u * sy - d.y) - d.radius);
  }
  return best;
}

}  // namespace hf_local_planner
