#include "hf_local_planner/walking_people.h"

#include <algorithm>
#include <cmath>

namespace hf_local_planner {

bool WalkingPeople::prepare(double now, double robot_x, double robot_y, const PeopleTracker& people,
                            const LocalObstacles& obstacles) {
  tau0_ = std::isfinite(obstacles.stamp()) ? clamp(now - obstacles.stamp(), 0.0, p_.obstacle_timeout) : 0.0;
  active_ = false;
  if (!(p_.people_predict_decel > 0 && !people.tracks().empty() && people.fresh(now))) {
    moving_.clear();
    grid_for_ = ~0ull;  // rebuild when people come back
    return false;
  }
  // the same tracks, points and grid anchor as last cycle: the same discs and grid
  if (grid_for_ == obstacles.gridBuilds() && tracks_for_ == people.version()) return active_ = !moving_.empty();
  grid_for_ = obstacles.gridBuilds();
  tracks_for_ = people.version();
  if (!collectDiscs(robot_x, robot_y, people.tracks(), obstacles.stamp())) return false;
  std::vector<Point2> kept;
  kept.reserve(obstacles.size());
  const double r2 = p_.people_motion_radius * p_.people_motion_radius;
  std::vector<double> rad2(moving_.size(), -1.0);
  for (const auto& q : obstacles.points()) {
    int owner = -1;
    double best = r2;
    for (size_t k = 0; k < moving_.size(); ++k) {
      const double dx = q.x - moving_[k].x, dy = q.y - moving_[k].y, d2 = dx * dx + dy * dy;
      if (d2 <= best) {
        best = d2;
        owner = static_cast<int>(k);
      }
    }
    if (owner < 0) kept.push_back(q);
    else rad2[owner] = std::max(rad2[owner], best);
  }
  size_t w = 0;
  for (size_t k = 0; k < moving_.size(); ++k)
    if (rad2[k] >= 0) {  // a person without obstacle points has nothing to carry
      moving_[w] = moving_[k];
      moving_[w].radius = std::sqrt(rad2[k]);
      ++w;
    }
  moving_.resize(w);
  if (moving_.empty()) return false;
  grid_.build(obstacles.anchorX(), obstacles.anchorY(), obstacles.halfSize(), p_.grid_resolution, kept);
  return active_ = true;
}

bool WalkingPeople::collectDiscs(double robot_x, double robot_y, const std::vector<PersonTrack>& tracks,
                                 double obstacles_stamp) {
  moving_.clear();
  for (const auto& t : tracks) {
    const double speed = std::hypot(t.vx, t.vy);
    if (t.history.empty() || !(speed >= p_.people_min_speed) || !(speed > 0)) continue;
    if (p_.people_predict_approaching_only && t.vx * (robot_x - t.x) + t.vy * (robot_y - t.y) <= 0) continue;
    // the person where the obstacle data saw them (cameras and lidar are not in sync; a person the
    // detector missed in the last frames walks on from their last detection)
    const double lag = clamp(obstacles_stamp - t.history.back()[0], -p_.obstacle_timeout, p_.obstacle_timeout);
    moving_.push_back({t.x + t.vx * lag, t.y + t.vy * lag, t.vx / speed, t.vy / speed, speed, 0.0});
  }
  return !moving_.empty();
}

Point2 WalkingPeople::discCentre(const MovingPerson& m, double t) const {
  // braking at people_predict_decel from the obstacle data's stamp: distance covered until it stops
  const double b = p_.people_predict_decel;
  const double tau = std::max(0.0, tau0_ + t), t_stop = m.speed / b;
  const double s = tau < t_stop ? m.speed * tau - 0.5 * b * tau * tau : 0.5 * m.speed * t_stop;
  return {m.x + m.ux * s, m.y + m.uy * s};
}

double WalkingPeople::distance(double x, double y, double t) const {
  double best = kInf;
  for (const auto& m : moving_) {
    const Point2 c = discCentre(m, t);
    best = std::min(best, std::hypot(x - c.x, y - c.y) - m.radius);
  }
  return best;
}

double WalkingPeople::segmentDistance(double ax, double ay, double bx, double by, double t) const {
  double best = kInf;
  const double sx = bx - ax, sy = by - ay, l2 = sx * sx + sy * sy;
  for (const auto& m : moving_) {
    const Point2 c = discCentre(m, t);
    const double u = l2 > 0 ? clamp(((c.x - ax) * sx + (c.y - ay) * sy) / l2, 0.0, 1.0) : 0.0;
    best = std::min(best, std::hypot(ax + u * sx - c.x, ay + u * sy - c.y) - m.radius);
  }
  return best;
}

}  // namespace hf_local_planner
