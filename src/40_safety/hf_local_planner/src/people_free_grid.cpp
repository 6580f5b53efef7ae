#include "hf_local_planner/people_free_grid.h"

#include <cmath>
#include <cstring>

namespace hf_local_planner {

bool PeopleFreeGrid::prepare(double now, const Request& r, const PeopleTracker& people,
                             const LocalObstacles& obstacles) {
  if (!(p_.nav_people_radius > 0) || people.centres().empty() || !people.fresh(now)) return false;
  std::vector<Point2> discount;
  for (const auto& c : people.centres())
    if (r.kind != Request::GOAL || std::hypot(c.x - r.x, c.y - r.y) > p_.nav_people_goal_radius) discount.push_back(c);
  if (discount.empty()) return false;
  const bool same = discount.size() == discounted_.size() &&
                    std::memcmp(discount.data(), discounted_.data(), discount.size() * sizeof(Point2)) == 0;
  if (grid_for_ == obstacles.gridBuilds() && same) return people_ > 0;
  grid_for_ = obstacles.gridBuilds();
  discounted_.swap(discount);
  ++version_;
  const double r2 = p_.nav_people_radius * p_.nav_people_radius;
  std::vector<Point2> kept;
  kept.reserve(obstacles.size());
  std::vector<unsigned char> near_someone(discounted_.size(), 0);
  for (const auto& q : obstacles.points()) {
    bool person = false;
    for (size_t k = 0; k < discounted_.size(); ++k) {
      const double dx = q.x - discounted_[k].x, dy = q.y - discounted_[k].y;
      if (dx * dx + dy * dy <= r2) {
        near_someone[k] = 1;
        person = true;
      }
    }
    if (!person) kept.push_back(q);
  }
  people_ = 0;
  for (auto f : near_someone) people_ += f;
  grid_.build(obstacles.anchorX(), obstacles.anchorY(), obstacles.halfSize(), p_.grid_resolution, kept, false);
  return people_ > 0;
}

}  // namespace hf_local_planner
