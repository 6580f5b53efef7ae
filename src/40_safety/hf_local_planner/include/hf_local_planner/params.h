// Validated parameters of the local planner (ROS-free).
//
// One flat key space shared by the ROS node (private parameters) and the Python module (a dict), declared
// with hf_param_check: unknown keys, wrong types and out-of-range values are errors that name the offending
// key (and the closest known key for a misspelling).
#pragma once

#include <string>

#include <hf_param_check/declarations.h>

namespace hf_local_planner {

// Velocity / acceleration limits of the base (defaults = hf_bringup/config/robot.yaml).
struct Limits {
  double max_v = 1.6;      // m/s forward
  double min_v = -0.3;     // m/s (reverse, <= 0)
  double max_omega = 2.0;  // rad/s
  double max_acc = 1.2;    // m/s^2 (speeding up)
  double max_dec = 2.0;    // m/s^2 (braking)
  double max_alpha = 3.0;  // rad/s^2
};

enum class PlannerMode { SAFER, PASSTHROUGH };

struct PlannerParams {
  Limits limits;
  double footprint_radius = 0.30;  // m, circular footprint (robot.yaml)
  double safety_margin = 0.25;     // m, inflation of the footprint for admissibility (at speed)
  // The margin scales with the rollout's speed (SAFER / dwa-style speed-dependent clearance): from
  // safety_margin_min at a standstill linearly to safety_margin at margin_full_speed and above. A robot
  // that keeps 0.2 m to every door jamb cannot pass a 1.05 m door with a 0.6 m footprint; at crawl speed
  // the braking-feasibility check still keeps the whole stopping arc (command_hold included) clear of
  // the smaller margin. Detected people keep safety_margin at every speed. 0: off (safety_margin always).
  double safety_margin_min = 0.0;   // m
  double margin_full_speed = 0.6;   // m/s
  double control_period = 0.05;    // s, one planning cycle (20 Hz)
  double horizon = 1.5;            // s, rollout length
  double command_hold = 0.0;       // s, how long the base keeps a command when no new one comes (its
                                   // cmd_vel timeout): each command must be safe for that long, then braking
  double path_step = 0.05;         // m, arc length between checked rollout points
  int samples_v = 21;              // samples along v in a window
  int samples_omega = 25;          // samples along omega in a window
  double focus_fraction = 0.5;     // focused window size / dynamic window size
  double focus_accept = 0.5;       // widen to the full window when the best focused sample is
                                   // farther than this (window-normalised) from the desired command
  double w_velocity = 1.0;         // weight: closeness to the desired command
  double w_progress = 2.0;         // weight: progress toward the goal (goal mode)
  double w_clearance = 0.6;        // weight: clearance along the rollout
  double w_ttc = 0.6;              // weight: time to contact along the rollout
  double w_smoothness = 0.1;       // weight: change from the current velocity
  double clearance_cap = 1.0;      // m, clearance beyond this scores the same
  double w_centring = 0.0;         // weight: clearance between safety_margin_min and safety_margin (a gap's centre)
  double recovery_eps = 0.02;      // m, inside the margin: a trajectory may dip this much below the current clearance
  double recovery_min_clearance = 0.05;  // m, inside the margin: hard floor of the clearance (never closer)
  double w_recovery = 1.0;         // weight (inside the margin): clearance gained at the rollout's end
  double stop_distance = 0.10;     // m, e-stop: obstacle this close to the footprint ahead
  bool estop_braking = true;       // e-stop distance += braking distance at the current speed + one period
  double estop_half_angle = 1.5708;  // rad, half-angle of the e-stop sector around the motion direction
  bool emergency_stop = true;        // independent e-stop on/off (ablation only)
  double obstacle_timeout = 0.5;     // s
  double odom_timeout = 0.25;        // s
  double request_timeout = 0.5;      // s
  double goal_tolerance = 0.10;      // m
  double yaw_tolerance = 0.10;       // rad (only when the goal has a finite yaw)
  double goal_k_v = 1.0;             // 1/s, proportional gain distance -> v
  double goal_k_omega = 2.0;         // 1/s, proportional gain heading error -> omega
  double goal_max_v = 1.2;           // m/s, speed cap of the goal controller
  double goal_decel = 1.0;           // m/s^2, v <= sqrt(2 goal_decel (d - tol)) near the goal
  double grid_resolution = 0.05;     // m, distance-transform cell size
  double nav_resolution = 0.10;      // m, cell of the navigation function (goal mode)
  double nav_extent = 4.0;           // m, half-size of the navigation grid
  double nav_recenter = 1.0;         // m, re-centre the navigation grid after this much motion
  double nav_buffer = 0.3;           // m, beyond the margin: cells closer than this cost more
  double nav_near_cost = 3.0;        // extra cost factor at the margin (linear to 0 at nav_buffer)
  double goal_snap_radius = 1.0;     // m, a goal inside the inflated footprint is reached at the free cells this close
  double nav_people_radius = 0.0;    // m, obstacle points this close to a detected person do not block the
                                     // navigation function (0 = people block it like furniture)
  double nav_people_cost = 2.0;      // path cost factor of the cells only people block (they step aside)
  double nav_people_goal_radius = 1.5;  // m, a person this close to the goal (the followed target) is not set aside
  // Walking people in the rollouts (0 = off: every obstacle point is static). A detected person moving
  // faster than people_min_speed carries the obstacle points within people_motion_radius of them along
  // their velocity in the rollouts, braking at people_predict_decel (the worst case of them stopping now).
  double people_predict_decel = 0.0;   // m/s^2
  // Only people closing on the robot move in the rollouts (their speed toward the robot > 0); people walking
  // away stay static obstacles, so none is credited the way it will have walked (the followed target).
  bool people_predict_approaching_only = false;
  double people_motion_radius = 0.35;  // m
  double people_min_speed = 0.3;       // m/s
  double people_velocity_window = 0.5; // s of detections the velocity is fitted over
  // A person who stops shows it in their last detections long before a line over the whole window does:
  // the speed credited is at most what the detections of the last people_stop_window seconds confirm along
  // the fitted direction (0 = off: the window's fit alone).
  double people_stop_window = 0.0;     // s
  double people_max_speed = 2.0;       // m/s, a faster estimate is an association error: static
  double lookahead = 1.0;            // m, carrot distance along the navigation function path
  double max_request = 100.0;        // |requested v|,|omega| above this (or non-finite) is rejected
  double intervention_tol_v = 0.05;      // m/s, output vs nominal difference counted as intervention
  double intervention_tol_omega = 0.10;  // rad/s
  bool rotate_in_place = true;       // when nothing is admissible and stopped, rotate toward the request
  PlannerMode mode = PlannerMode::SAFER;

  double inflatedRadius() const { return footprint_radius + safety_margin; }
  // The margin scales with speed (safety_margin_min set and below safety_margin).
  bool speedScaledMargin() const { return safety_margin_min > 0 && safety_margin > safety_margin_min; }
  // The margin a motion at `speed` (m/s, |v|) keeps to static obstacles: safety_margin_min at 0, rising
  // linearly to safety_margin at margin_full_speed; never below safety_margin_min, never above safety_margin.
  double marginAt(double speed) const {
    if (!speedScaledMargin()) return safety_margin;
    const double f = speed >= margin_full_speed ? 1.0 : (speed > 0 ? speed / margin_full_speed : 0.0);
    return safety_margin_min + (safety_margin - safety_margin_min) * f;
  }
  // The highest speed whose margin is at most `margin` (its inverse; 0 below safety_margin_min).
  double speedForMargin(double margin) const {
    if (!speedScaledMargin() || margin >= safety_margin) return 1e9;
    if (!(margin > safety_margin_min)) return 0.0;
    return margin_full_speed * (margin - safety_margin_min) / (safety_margin - safety_margin_min);
  }
};

using ParamError = hf_param_check::ParamError;
using ParamValue = hf_param_check::Value;
using ParamMap = hf_param_check::ValueMap;

// The planner's parameters, declared once (type, default = PlannerParams{}, range, doc, live): the node's
// private parameters, the Python module's dict keys, the docs table and the dynamic_reconfigure .cfg.
const hf_param_check::Declarations<PlannerParams>& plannerDeclarations();

// Merge `values` over the defaults and validate; throws ParamError.
PlannerParams parseParams(const ParamMap& values, const std::string& where = "");
// The parameters as a map (for printing / Python).
ParamMap toMap(const PlannerParams& p);
std::string modeName(PlannerMode m);

}  // namespace hf_local_planner
