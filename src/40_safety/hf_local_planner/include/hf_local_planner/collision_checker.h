// Rolls a command out (TrajectoryGenerator) through the obstacles: the static distance grid and the discs
// of walking people, to the first contact with the inflated footprint.
#pragma once

#include "hf_local_planner/distance_grid.h"
#include "hf_local_planner/params.h"
#include "hf_local_planner/people_margin.h"
#include "hf_local_planner/trajectory.h"
#include "hf_local_planner/trajectory_generator.h"
#include "hf_local_planner/walking_people.h"

namespace hf_local_planner {

constexpr double kModelSlack = 0.01;  // m, the base's ramp vs the rollout model

// What the rollouts must not meet this cycle.
// With a speed-scaled margin (safety_margin_min < safety_margin) the static points are kept at the
// rollout speed's margin, the people (walking discs and PeopleMargin's discs) at safety_margin.
struct ClearanceField {
  const DistanceGrid* grid;       // the static obstacle points
  const WalkingPeople* walking;   // null: nobody walks
  const PeopleMargin* people = nullptr;  // null: no detected person's points keep the full margin
  // distance from (x, y) to the nearest obstacle (people included) `t` s from now, searched within limit
  double distanceNow(double x, double y, double limit, double t) const;
};

class CollisionChecker {
 public:
  CollisionChecker(const PlannerParams& params, const TrajectoryGenerator& gen) : p_(params), gen_(gen) {}

  // Roll (v, omega) out from s through the field into *traj (its samples reused; kept only with keep_samples:
  // the progress critic and the recorded rollouts need them, a velocity request's search does not).
  void rollOut(const RobotState& s, double v, double omega, const ClearanceField& field, Trajectory* traj,
               bool keep_samples = true) const;

 private:
  struct Walk;
  void checkStep(Walk& w, double step, double dtheta, double h, bool keep) const;
  void standingStill(Walk& w) const;
  void recovery(Walk& w) const;
  const PlannerParams& p_;
  const TrajectoryGenerator& gen_;
};

}  // namespace hf_local_planner
