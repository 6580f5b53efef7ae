// Detected people keep the full safety_margin: with a speed-scaled margin (safety_margin_min <
// safety_margin) a slow robot may pass furniture and door jambs closer, never a person. The obstacle
// points within people_motion_radius of a fresh detected person are theirs; the rollouts keep
// safety_margin from them, through their own distance grid (as exact as the static one: discs around a
// detected centre that is off by a few cm would keep the robot farther behind its target). Walking
// people (WalkingPeople's moving discs) are left to those.
#pragma once

#include <cstdint>
#include <vector>

#include "hf_local_planner/distance_grid.h"
#include "hf_local_planner/local_obstacles.h"
#include "hf_local_planner/params.h"
#include "hf_local_planner/people_tracker.h"
#include "hf_local_planner/walking_people.h"

namespace hf_local_planner {

class PeopleMargin {
 public:
  explicit PeopleMargin(const PlannerParams& params) : p_(params) {}

  // This cycle's people points (none when the margin is constant, nobody is detected or the detections
  // are stale); the grid is rebuilt when the obstacle grid or the people changed.
  void prepare(double now, const PeopleTracker& people, const LocalObstacles& obstacles, const WalkingPeople& walking);
  void deactivate() { active_ = false; }
  bool active() const { return active_; }
  size_t pointCount() const { return points_.size(); }
  // Exact distance from (x, y) to the nearest person point, searched within `limit`.
  double distance(double x, double y, double limit) const { return grid_.segmentDistance(x, y, x, y, limit); }
  // Distance from the step a-b (arc length `step`) to the people's points: a lower bound from the grid,
  // exact (within `limit`) where that bound is below `limit`.
  double segmentDistance(double ax, double ay, double bx, double by, double step, double limit) const;

 private:
  const PlannerParams& p_;
  DistanceGrid grid_;
  std::vector<Point2> points_, centres_;
  uint64_t grid_for_ = ~0ull;
  bool active_ = false;
};

}  // namespace hf_local_planner
