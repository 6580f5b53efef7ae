// The independent emergency stop (SAFER's corridor check) on a command, against the raw obstacle points.
#pragma once

#include <string>
#include <vector>

#include "hf_local_planner/params.h"
#include "hf_local_planner/types.h"
#include "hf_local_planner/walking_people.h"

namespace hf_local_planner {

class EmergencyStop {
 public:
  explicit EmergencyStop(const PlannerParams& params) : p_(params) {}

  // True (with why) when the command (v_out, omega_out) from s must be zeroed: (a) an obstacle within
  // stop_distance of the footprint in the sector around the motion direction; (b) with estop_braking, an
  // obstacle in the corridor of the footprint's width along the command's arc, closer along it than
  // stop_distance + one period of travel + the braking distance at the current speed. A walking
  // person's point (walking: null when nobody walks) is credited what they cover braking.
  bool check(const RobotState& s, double v_out, double omega_out, const std::vector<Point2>& obstacles,
             const WalkingPeople* walking, std::string* why) const;

 private:
  struct Corridor;
  __attribute__((always_inline)) bool hits(const Corridor& c, const Point2& q, const WalkingPeople* walking,
                                          std::string* why) const;
  const PlannerParams& p_;
};

}  // namespace hf_local_planner
