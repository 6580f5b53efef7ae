// The command without obstacles: a velocity request limited to the robot, or the goal controller.
#pragma once

#include <string>

#include <hf_geometry/angles.h>

#include "hf_local_planner/params.h"
#include "hf_local_planner/types.h"

namespace hf_local_planner {

class NominalController {
 public:
  explicit NominalController(const PlannerParams& params) : p_(params) {}

  // Nominal (obstacle-free) desired command for a request, not yet limited to the window; false (with
  // why) for a rejected or missing request.
  bool desiredCommand(const RobotState& s, const Request& r, Command* cmd, std::string* why) const;
  // Goal controller toward (tx, ty) with `remaining` metres of path left to the goal.
  Command goalController(const RobotState& s, double tx, double ty, double remaining) const;
  // Standing still, turning toward (tx, ty).
  Command faceToward(const RobotState& s, double tx, double ty) const;

 private:
  const PlannerParams& p_;
};

using hf_geometry::wrapAngle;

}  // namespace hf_local_planner
