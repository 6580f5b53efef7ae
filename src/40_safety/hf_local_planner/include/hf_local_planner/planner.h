// SAFER-style dynamic-window local planner with braking-feasibility constraints and an independent
// emergency stop (ROS-free; used by local_planner_node and by the Python module planner_core).
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <limits>
#include <string>
#include <vector>

#include "hf_local_planner/distance_grid.h"
#include "hf_local_planner/params.h"

namespace hf_local_planner {

constexpr double kNever = -std::numeric_limits<double>::infinity();  // "no stamp yet"

struct RobotState {
  double x = 0, y = 0, yaw = 0;  // pose in odom
  double v = 0, omega = 0;       // measured velocity (base_link)
  double stamp = kNever;         // s, time of the odometry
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

struct Rollout {
  double v, omega;
  bool admissible;
  double score;
  std::vector<Point2> points;
};

class Planner {
 public:
  explicit Planner(const PlannerParams& params = PlannerParams());

  // Obstacle points in odom (z ignored). Non-finite points are dropped (counted). An empty set is
  // valid (free space). `stamp` is the time of the data.
  void set_obstacles(const std::vector<Point2>& pts, double stamp);
  void set_obstacles(const double* xy, size_t n, size_t stride, double stamp);
  void clear_obstacles();  // back to "no data" (stale)

  // Detected people (centres in odom, `stamp` = time of the detections). With nav_people_radius > 0
  // the obstacle points within that radius of a person do not block the navigation function (a person
  // standing in a doorway steps aside; routing round the building is wrong), their cells cost
  // nav_people_cost instead. The points still constrain every rollout and the emergency stop. People
  // older than obstacle_timeout are ignored. Non-finite centres are dropped.
  // With people_predict_decel > 0 the people of successive stamps are also associated (nearest
  // neighbour; detections closer than 0.4 m merged, e.g. one person seen by two cameras) and their
  // velocities fitted over people_velocity_window: see MovingPerson.
  void set_people(const std::vector<Point2>& centres, double stamp);
  void clear_people();
  size_t people_count() const { return people_.size(); }

  // A tracked person (odom, at the stamp of their last detection).
  struct PersonTrack {
    double x = 0, y = 0, vx = 0, vy = 0;
    std::deque<std::array<double, 3>> history;  // (stamp, x, y)
  };
  const std::vector<PersonTrack>& people_tracks() const { return tracks_; }
  // A walking person as the rollouts see them this cycle: the disc (centre at the obstacle data's
  // stamp, radius covering their obstacle points) moves along (ux, uy) by speed * tau - decel * tau^2 / 2
  // until it stops, tau counted from that stamp.
  struct MovingPerson {
    double x, y, ux, uy, speed, radius;
  };
  const std::vector<MovingPerson>& moving_people() const { return moving_; }

  // One control cycle at time `now`.
  PlanOutput plan(const RobotState& state, const Request& request, double now);

  const PlannerParams& params() const { return p_; }
  uint32_t interventions() const { return interventions_; }
  size_t dropped_points() const { return dropped_points_; }
  size_t obstacle_count() const { return obstacles_.size(); }
  void reset_interventions() { interventions_ = 0; }

  // Keep the rollouts of the last cycle (for rviz); off by default (costs time).
  void set_record_rollouts(bool on) { record_ = on; }
  const std::vector<Rollout>& rollouts() const { return rollouts_; }
  int chosen_rollout() const { return chosen_; }

  // --- building blocks, public for tests ---
  struct Window {
    double v_lo, v_hi, w_lo, w_hi;
  };
  // Velocities reachable within one control period from (v, omega) under the limits.
  Window dynamic_window(double v, double omega) const;
  // Nominal (obstacle-free) desired command for a request, not yet limited to the window.
  bool desired_command(const RobotState& s, const Request& r, double* v, double* omega, std::string* why) const;
  // Goal controller toward (tx, ty) with `remaining` metres of path left to the goal.
  void goal_controller(const RobotState& s, double tx, double ty, double remaining, double* v, double* omega) const;
  struct Evaluation {
    bool admissible = false;
    double contact_arc = 0;      // m, arc length to first contact with the inflated footprint (inf: none)
    double stop_arc = 0;         // m, arc length needed: one period of ramp + braking at the limits
    double min_clearance = 0;    // m, min (distance - inflated radius) along the rollout
    double time_to_contact = 0;  // s (horizon when none)
    double end_x = 0, end_y = 0, end_yaw = 0, min_goal_dist = 0;
    bool recovering = false;     // started inside the margin (recovery rule applied)
    double clearance_gain = 0;   // m, recovering: exact clearance at the rollout's end minus now
    double horizon_x = 0, horizon_y = 0;  // pose after `horizon` s (scoring; the rollout may run longer)
    double horizon_gain = 0;     // m, recovering: clearance at the horizon pose minus now (scoring)
  };
  // Evaluate command (v, omega) from state s against the current grid (call prepare_grid first).
  Evaluation evaluate(const RobotState& s, double v, double omega, const Request* goal,
                      std::vector<Point2>* points = nullptr) const;
  void prepare_grid(double cx, double cy);
  const DistanceGrid& grid() const { return grid_; }
  // Rebuild the distance grid when the obstacles changed or the robot (cx, cy) moved nav_recenter
  // from the grid's anchor (no-op otherwise).
  // Navigation function toward a goal (Dijkstra over the local grid, obstacles inflated by the
  // footprint + margin are traversable only at a high penalty; a goal outside the grid is reached
  // through the grid border). Call prepare_grid first.
  void build_navigation(double gx, double gy, double cx, double cy);
  double nav_value(double x, double y) const;        // m of path to the goal (interpolated)
  void nav_carrot(double x, double y, double lookahead, double* cx, double* cy) const;
  // Benchmarks: always search the full window as well.
  void set_force_full_window(bool on) { force_full_ = on; }
  // Braking distance (arc length) from (v, omega) at the limits, curvature preserved.
  double braking_arc(double v, double omega) const;

 private:
  PlanOutput finish(PlanOutput out, const RobotState& s, double now, double t0_ms);
  void brake(const RobotState& s, double desired_omega, bool allow_rotate, double* v, double* omega) const;
  // Independent e-stop for the command (v_out, omega_out) from s: true (with why) if it must be zeroed.
  bool estop_check(const RobotState& s, double v_out, double omega_out, std::string* why) const;

  void commit_obstacles(double stamp);
  void update_tracks(double stamp);
  // Split the walking people's points off into discs (moving_) and build motion_grid_ from the rest;
  // false (rollouts use grid_) when nobody walks.
  bool prepare_motion(double now, double robot_x, double robot_y);
  // Distance from (x, y) to the nearest walking person's disc at `t` s after now (inf: nobody walks).
  Point2 disc_centre(const MovingPerson& m, double t) const;  // where the disc is `t` s after now
  double moving_distance(double x, double y, double t) const;
  double moving_segment_distance(double ax, double ay, double bx, double by, double t) const;
  const DistanceGrid& rollout_grid() const { return motion_active_ ? motion_grid_ : grid_; }
  // The grid of the obstacle points away from people (navigation only); false when no fresh people.
  bool prepare_static_grid(double now, const Request& r);

  PlannerParams p_;
  std::vector<Point2> obstacles_, incoming_;
  double obstacles_stamp_ = kNever;
  bool have_obstacles_ = false;
  size_t dropped_points_ = 0;
  DistanceGrid grid_;
  double grid_half_ = 0;
  uint32_t interventions_ = 0;
  bool record_ = false;
  std::vector<Rollout> rollouts_;
  int chosen_ = -1;
  bool force_full_ = false;
  // navigation function
  int nav_n_ = 0;
  double nav_res_ = 0.1, nav_ox_ = 0, nav_oy_ = 0;
  bool nav_active_ = false;
  bool nav_snapped_ = false;  // the goal cell is blocked: seeded from the free cells near it
  double nav_gx_ = 0, nav_gy_ = 0;
  uint64_t nav_builds_ = 0;
  // distance grid anchor / cache
  uint64_t obstacles_version_ = 0, grid_version_ = 0, grid_builds_ = 0;
  bool grid_built_ = false;
  double grid_ax_ = 0, grid_ay_ = 0;
  std::vector<double> nav_h_;
  double nav_offset_ = 0;
  std::vector<std::vector<std::pair<int, double>>> nav_buckets_;
  std::vector<unsigned char> nav_blocked_;
  std::vector<float> nav_cost_;
  // people (navigation function only)
  std::vector<Point2> people_;
  double people_stamp_ = kNever;
  DistanceGrid static_grid_;       // the obstacle points farther than nav_people_radius from every person
  uint64_t static_grid_for_ = ~0ull;  // grid_builds_ it was built on
  std::vector<Point2> discounted_;  // the people it set aside (all but the one at the goal)
  uint64_t discount_version_ = 0;
  bool nav_people_ = false;        // this cycle's navigation function uses static_grid_
  uint64_t nav_people_version_ = ~0ull;  // discount_version_ of the navigation function (~0: built without)
  uint32_t static_people_ = 0;     // people near whom points were set aside in static_grid_
  // people tracks and their motion in the rollouts
  std::vector<PersonTrack> tracks_;
  double tracks_stamp_ = kNever;
  uint64_t tracks_version_ = 0;
  std::vector<MovingPerson> moving_;
  DistanceGrid motion_grid_;       // the obstacle points not carried by a walking person
  uint64_t motion_grid_for_ = ~0ull, motion_tracks_for_ = ~0ull;
  bool motion_active_ = false;
  double motion_tau0_ = 0;         // s from the obstacle stamp to now
};

double wrap_angle(double a);

}  // namespace hf_local_planner
