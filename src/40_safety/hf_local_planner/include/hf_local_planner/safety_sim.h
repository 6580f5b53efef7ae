// Closed-loop kinematic safety simulation of the planner (no ROS): a unicycle base that follows the
// commanded velocity under the acceleration limits, a synthetic 360-degree lidar that samples the
// obstacle surfaces at 10 Hz (points in odom), and scripted scenarios (walls, doorways, pillars, a
// person stepping in front) commanded by a goal behind the obstacle or a velocity straight into it.
#pragma once

#include <string>
#include <vector>

#include "hf_local_planner/planner.h"

namespace hf_local_planner {
namespace sim {

struct Segment {
  double x0, y0, x1, y1;
};
struct Circle {
  double x, y, r;
};
struct Waypoint {
  double t, x, y;  // a moving person's centre at time t (piecewise linear, held after the last)
};

struct Scenario {
  std::string name;
  std::vector<Segment> walls;
  std::vector<Circle> pillars;
  std::vector<Waypoint> person;  // empty: no person
  double person_radius = 0.25;
  bool person_detected = false;  // the person's centre goes to Planner::set_people with every scan
  double start_x = 0, start_y = 0, start_yaw = 0, start_v = 1.0;
  Request::Kind kind = Request::VELOCITY;
  double req_v = 1.0, req_omega = 0.0;  // VELOCITY
  double goal_x = 0, goal_y = 0;        // GOAL
  double duration = 10.0;               // s
  double noise = 0.0;                   // m, std-dev of Gaussian noise on every lidar point (x and y)
  double dropout = 0.0;                 // fraction of lidar points lost
  // Success criterion besides safety: pass beyond x (passing scenarios), end stopped before the
  // obstacle, or either (the planner may go around or stop).
  enum Expect { PASS, STOP, ANY };
  Expect expect = ANY;
  double pass_x = 0;
};

struct Result {
  std::string name;
  int collisions = 0;              // contact episodes of the footprint with an obstacle
  double min_clearance = 1e9;      // m, footprint -> nearest obstacle surface, over the run
  // m, min over the run, while the robot closes in on a wall or pillar (its clearance falling faster than
  // 0.05 m/s), of that clearance minus the margin the planner keeps at the base's speed then
  // (PlannerParams::marginAt(|v|)); >= 0 (minus the sampling slack): it never approached an obstacle
  // with less than its speed's margin (moving along or away inside it is allowed)
  double min_margin_excess = 1e9;
  double min_person_clearance = 1e9;  // m, footprint -> the person's surface, over the run
  double max_speed_ratio = 0;      // max over commands of |v| / limit and |omega| / limit
  double max_accel_ratio = 0;      // max over commands of the change vs the measured velocity / (limit * dt)
  unsigned interventions = 0, estops = 0, cycles = 0;
  double final_x = 0, final_y = 0, final_v = 0;
  double y_at_pass = 0;             // y where the robot first crossed pass_x (PASS scenarios)
  double pass_time = -1;            // s when it first crossed pass_x (-1: never)
  bool passed = false;              // reached pass_x (PASS scenarios)
  bool stopped = false;             // ends with |v| < 0.05
  bool success = false;             // the scenario's own criterion
  double median_cycle_ms = 0;
  double mean_sampled = 0;
};

// The built-in scenarios (walls, doorways, pillars, person), each with a velocity and a goal variant,
// the robot starting at 1 m/s, the velocity request 1 m/s and the goal controller capped at 1 m/s.
std::vector<Scenario> scenarios();
// The planner parameters of the safety loop: the defaults with goal_max_v = 1 m/s.
PlannerParams loop_params();
std::string expect_name(Scenario::Expect e);
Result run(const Scenario& sc, const PlannerParams& params, double control_period = 0.05, double lidar_rate = 10.0);

// Distance from (x, y) to the scenario's obstacles at time t (surfaces, i.e. minus radii).
double obstacle_distance(const Scenario& sc, double t, double x, double y);
// Lidar-like points on the obstacle surfaces at time t within `range` of (x, y).
std::vector<Point2> sample_points(const Scenario& sc, double t, double x, double y, double range, double spacing = 0.05);

}  // namespace sim
}  // namespace hf_local_planner
