// One rolled-out command: its path (as far as it was checked) and what it meets on the way.
#pragma once

#include <vector>

#include "hf_local_planner/types.h"

namespace hf_local_planner {

struct TrajectorySample {
  double x, y, t;  // odom, s after now
};

struct Trajectory {
  double v = 0, omega = 0;                // the command
  std::vector<TrajectorySample> samples;  // the start, then the end of every checked step
  double arc = 0;                         // m travelled (checked part)
  double stop_arc = 0;                    // m needed: one period of ramp + braking at the limits
  double horizon_x = 0, horizon_y = 0;    // pose after `horizon` s (scoring; the rollout may run longer)
  double end_x = 0, end_y = 0, end_yaw = 0, end_t = 0;  // where the checked part ends
  // against the obstacles (CollisionChecker)
  bool contact = false;        // meets the inflated footprint (+ slack)
  double contact_arc = 0;      // m, arc length to the first contact (inf: none)
  double min_clearance = 0;    // m, min (distance - inflated radius) up to the contact
  double time_to_contact = 0;  // s (horizon when none)
  bool recovering = false;     // started inside the margin (recovery rule applies)
  double clearance_now = 0;    // m, distance to the obstacles at the start (D0)
  double clearance_gain = 0;   // m, recovering: clearance at the end minus now
  double horizon_gain = 0;     // m, recovering: clearance at the horizon pose minus now
};

}  // namespace hf_local_planner
