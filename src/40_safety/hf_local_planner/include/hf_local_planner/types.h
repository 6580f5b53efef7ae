// The planner's value types: robot state, requests, commands, windows, status and recorded rollouts.
#pragma once

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "hf_local_planner/distance_grid.h"

namespace hf_local_planner {

constexpr double kNever = -std::numeric_limits<double>::infinity();  // "no stamp yet"
constexpr double kInf = std::numeric_limits<double>::infinity();

struct RobotState {
  double x = 0, y = 0, yaw = 0;  // pose in odom
  double v = 0, omega = 0;       // measured velocity (base_link)
  double stamp = kNever;         // s, time of the odometry
  static RobotState at(double x, double y, double yaw, double v, double omega, double stamp) {
    return RobotState{x, y, yaw, v, omega, stamp};
  }
};

struct Request {
  enum Kind { NONE, VELOCITY, GOAL };
  Kind kind = NONE;
  double v = 0, omega = 0;  // VELOCITY: requested (v, omega)
  double x = 0, y = 0;      // GOAL: position in odom
  double yaw = std::numeric_limits<double>::quiet_NaN();  // GOAL: optional final yaw (NaN = none)
  double stamp = kNever;
  static Request velocity(double v, double omega, double stamp) {
    Request r;
    r.kind = VELOCITY;
    r.v = v;
    r.omega = omega;
    r.stamp = stamp;
    return r;
  }
  static Request goal(double x, double y, double stamp, double yaw = std::numeric_limits<double>::quiet_NaN()) {
    Request r;
    r.kind = GOAL;
    r.x = x;
    r.y = y;
    r.yaw = yaw;
    r.stamp = stamp;
    return r;
  }
};

// A velocity command (v, omega).
struct Command {
  double v, omega;
};

// Velocities reachable within one control period.
struct Window {
  double v_lo, v_hi, w_lo, w_hi;
};

// Same values as hf_msgs/PlannerStatus.mode
enum StatusMode : uint8_t { MODE_IDLE = 0, MODE_VELOCITY = 1, MODE_GOAL = 2, MODE_PASSTHROUGH = 3 };

struct PlanStatus {
  uint8_t mode = MODE_IDLE;
  bool emergency_stop = false;  // the independent e-stop fired this cycle
  bool intervened = false;      // output differs from the nominal command for safety
  bool admissible = false;      // the output is an admissible (braking-feasible) trajectory
  bool fallback = false;        // the full window was searched
  uint32_t interventions = 0;   // count since start / reset
  uint32_t sampled = 0, admissible_count = 0;
  double min_clearance = std::numeric_limits<double>::infinity();  // m, footprint -> nearest point now
  double cycle_ms = 0;
  double nominal_v = 0, nominal_omega = 0;  // the command without obstacles (request / goal controller)
  uint32_t people = 0;                       // people the navigation function let the path through
  std::string reason;                        // empty when nominal
};

struct PlanOutput {
  double v = 0, omega = 0;
  PlanStatus status;
};

// A rollout of the last cycle as recorded for rviz (Planner::setRecordRollouts).
struct Rollout {
  double v, omega;
  bool admissible;
  double score;
  std::vector<Point2> points;
};

// printf-style text with one number (the planner's reasons).
inline std::string formatReason(const char* f, double a) {
  char buf[160];
  std::snprintf(buf, sizeof(buf), f, a);
  return buf;
}

inline double clamp(double x, double lo, double hi) { return std::min(std::max(x, lo), hi); }

}  // namespace hf_local_planner
