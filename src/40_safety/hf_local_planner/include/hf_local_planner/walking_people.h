// Walking people in the rollouts: the obstacle points a walking person carries (within
// people_motion_radius of their track) become a disc that moves along their velocity, braking at
// people_predict_decel (the worst case of them stopping now); the rest stays in a static grid.
#pragma once

#include <cstdint>
#include <vector>

#include "hf_local_planner/distance_grid.h"
#include "hf_local_planner/local_obstacles.h"
#include "hf_local_planner/params.h"
#include "hf_local_planner/people_tracker.h"

namespace hf_local_planner {

// A walking person as the rollouts see them this cycle: the disc (centre at the obstacle data's
// stamp, radius covering their obstacle points) moves along (ux, uy) by speed * tau - decel * tau^2 / 2
// until it stops, tau counted from that stamp.
struct MovingPerson {
  double x, y, ux, uy, speed, radius;
};

class WalkingPeople {
 public:
  explicit WalkingPeople(const PlannerParams& params) : p_(params) {}

  // Split the walking people's points off into discs and build grid() from the rest; active() is false
  // (the rollouts use the obstacles' grid) when nobody walks.
  bool prepare(double now, double robot_x, double robot_y, const PeopleTracker& people,
               const LocalObstacles& obstacles);
  void deactivate() { active_ = false; }
  bool active() const { return active_; }
  const std::vector<MovingPerson>& discs() const { return moving_; }
  const DistanceGrid& grid() const { return grid_; }  // the obstacle points nobody walking carries

  // Where the disc is `t` s after now.
  Point2 discCentre(const MovingPerson& m, double t) const;
  // Distance from (x, y) (the segment a-b) to the nearest disc at `t` s after now (inf: nobody walks).
  double distance(double x, double y, double t) const;
  double segmentDistance(double ax, double ay, double bx, double by, double t) const;

 private:
  bool collectDiscs(double robot_x, double robot_y, const std::vector<PersonTrack>& tracks, double obstacles_stamp);
  const PlannerParams& p_;
  std::vector<MovingPerson> moving_;
  DistanceGrid grid_;
  uint64_t grid_for_ = ~0ull, tracks_for_ = ~0ull;
  bool active_ = false;
  double tau0_ = 0;  // s from the obstacle stamp to now
};

}  // namespace hf_local_planner
