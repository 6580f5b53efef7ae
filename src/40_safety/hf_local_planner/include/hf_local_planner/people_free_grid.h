// The distance grid of the obstacle points away from the detected people (nav_people_radius > 0): the
// navigation function lets its path through people (a person standing in a doorway steps aside), at
// nav_people_cost instead of the obstacle penalty. The rollouts and the e-stop still see every point.
#pragma once

#include <cstdint>
#include <vector>

#include "hf_local_planner/distance_grid.h"
#include "hf_local_planner/local_obstacles.h"
#include "hf_local_planner/params.h"
#include "hf_local_planner/people_tracker.h"

namespace hf_local_planner {

class PeopleFreeGrid {
 public:
  explicit PeopleFreeGrid(const PlannerParams& params) : p_(params) {}

  // Build grid() (same anchor and size as the obstacles' grid, so that both agree cell by cell) for this
  // cycle; false when no fresh people are near obstacle points. The person the goal stands short of (the
  // followed target) keeps blocking the path: the robot stops short of them as without people.
  bool prepare(double now, const Request& r, const PeopleTracker& people, const LocalObstacles& obstacles);
  const DistanceGrid& grid() const { return grid_; }
  uint32_t people() const { return people_; }     // people near whom points were set aside
  uint64_t version() const { return version_; }  // changes whenever the people set aside do

 private:
  const PlannerParams& p_;
  DistanceGrid grid_;
  uint64_t grid_for_ = ~0ull;    // LocalObstacles::gridBuilds() it was built on
  std::vector<Point2> discounted_;  // the people it set aside (all but the one at the goal)
  uint64_t version_ = 0;
  uint32_t people_ = 0;
};

}  // namespace hf_local_planner
