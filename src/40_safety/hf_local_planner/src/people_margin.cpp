#include "hf_local_planner/people_margin.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace hf_local_planner {

void PeopleMargin::prepare(double now, const PeopleTracker& people, const LocalObstacles& obstacles,
                           const WalkingPeople& walking) {
  active_ = false;
  if (!p_.speedScaledMargin() || people.centres().empty() || !people.fresh(now) || !obstacles.valid()) return;
  std::vector<Point2> centres;
  for (const auto& c : people.centres()) {
    bool walks = false;
    if (walking.active())
      for (const auto& m : walking.discs()) walks = walks || std::hypot(c.x - m.x, c.y - m.y) <= p_.people_motion_radius;
    if (!walks) centres.push_back(c);
  }
  if (centres.empty()) return;
  const bool same = centres.size() == centres_.size() &&
                    std::memcmp(centres.data(), centres_.data(), centres.size() * sizeof(Point2)) == 0;
  if (!(same && grid_for_ == obstacles.gridBuilds())) {
    grid_for_ = obstacles.gridBuilds();
    centres_.swap(centres);
    points_.clear();
    const double r2 = p_.people_motion_radius * p_.people_motion_radius;
    for (const auto& q : obstacles.points())
      for (const auto& c : centres_) {
        const double dx = q.x - c.x, dy = q.y - c.y;
        if (dx * dx + dy * dy <= r2) {
          points_.push_back(q);
          break;
        }
      }
    if (!points_.empty())
      grid_.build(obstacles.anchorX(), obstacles.anchorY(), obstacles.halfSize(), p_.grid_resolution, points_);
  }
  active_ = !points_.empty();  // nobody with points: nothing the robot can meet
}

double PeopleMargin::segmentDistance(double ax, double ay, double bx, double by, double step, double limit) const {
  const double lower = std::min(grid_.distance(ax, ay), grid_.distance(bx, by)) - 0.5 * step;
  if (lower >= limit) return lower;
  return grid_.segmentDistance(ax, ay, bx, by, limit);
}

}  // namespace hf_local_planner
