// Detected people keep the full safety_margin: with a speed-scaled margin (safety_margin_min <
// safety_margin) a slow robot may pass furniture and door jambs closer, never a person. Each fresh
// detected person with obstacle points within people_motion_radius becomes a disc covering those points;
// the rollouts keep safety_margin from the discs (walking people already are moving discs: WalkingPeople).
#pragma once

#include <vector>

#include "hf_local_planner/local_obstacles.h"
#include "hf_local_planner/params.h"
#include "hf_local_planner/people_tracker.h"
#include "hf_local_planner/walking_people.h"

namespace hf_local_planner {

struct PersonDisc {
  double x, y, radius;
};

class PeopleMargin {
 public:
  explicit PeopleMargin(const PlannerParams& params) : p_(params) {}

  // This cycle's discs (none when the margin is constant, nobody is detected or the detections are
  // stale); people moving as WalkingPeople discs are left to those.
  void prepare(double now, const PeopleTracker& people, const LocalObstacles& obstacles, const WalkingPeople& walking);
  void deactivate() { discs_.clear(); }
  bool active() const { return !discs_.empty(); }
  const std::vector<PersonDisc>& discs() const { return discs_; }
  // Distance from (x, y) (the segment a-b) to the nearest disc's edge (inf: none).
  double distance(double x, double y) const;
  double segmentDistance(double ax, double ay, double bx, double by) const;

 private:
  const PlannerParams& p_;
  std::vector<PersonDisc> discs_;
};

}  // namespace hf_local_planner
