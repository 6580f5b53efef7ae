#include "hf_local_planner/params.h"

#include <cmath>

namespace hf_local_planner {

using hf_param_check::Range;

namespace {
const PlannerParams kDefaults;  // the defaults are the struct's (robot.yaml's limits and footprint)

// One statement per parameter (a table, longer than 80 lines on purpose: splitting it would scatter the one
// list a reader looks for). Live (dynamic_reconfigure) parameters: the score weights, the goal controller and the speed limits (the
// node never lets a live limit exceed the one it started with: the robot's hard limits).
void declare(hf_param_check::Declarations<PlannerParams>& d) {
  d.add("max_v", &PlannerParams::limits, &Limits::max_v, kDefaults.limits.max_v, Range::openClosed(0.0, 5.0),
        "m/s, highest forward speed (robot.yaml robot/limits/max_v)").live();
  d.add("min_v", &PlannerParams::limits, &Limits::min_v, kDefaults.limits.min_v, Range::atMost(0.0),
        "m/s, lowest (reverse) speed, <= 0 (robot.yaml)");
  d.add("max_omega", &PlannerParams::limits, &Limits::max_omega, kDefaults.limits.max_omega, Range::openClosed(0.0, 10.0),
        "rad/s, highest turn rate (robot.yaml)").live();
  d.add("max_acc", &PlannerParams::limits, &Limits::max_acc, kDefaults.limits.max_acc, Range::positive(),
        "m/s^2, highest acceleration (robot.yaml)");
  d.add("max_dec", &PlannerParams::limits, &Limits::max_dec, kDefaults.limits.max_dec, Range::positive(),
        "m/s^2, braking deceleration (robot.yaml)");
  d.add("max_alpha", &PlannerParams::limits, &Limits::max_alpha, kDefaults.limits.max_alpha, Range::positive(),
        "rad/s^2, highest angular acceleration (robot.yaml)");
  d.add("footprint_radius", &PlannerParams::footprint_radius, kDefaults.footprint_radius, Range::positive(),
        "m, circular footprint (robot.yaml)");
  d.add("safety_margin", &PlannerParams::safety_margin, kDefaults.safety_margin, Range::nonNegative(),
        "m, footprint inflation: no admissible trajectory (incl. its braking) comes closer; the margin at "
        "speed (margin_full_speed and above) and to detected people at every speed");
  d.add("safety_margin_min", &PlannerParams::safety_margin_min, kDefaults.safety_margin_min, Range::offOrClosed(0.01, 1.0),
        "m, the margin to furniture and walls at a standstill: a rollout at speed |v| keeps safety_margin_min + "
        "(safety_margin - safety_margin_min) * min(1, |v| / margin_full_speed), so the robot passes a narrow "
        "door slowly; detected people keep safety_margin; the e-stop's stop_distance shrinks by the same "
        "factor (0 = off: safety_margin at every speed; must not exceed safety_margin)");
  d.add("margin_full_speed", &PlannerParams::margin_full_speed, kDefaults.margin_full_speed, Range::openClosed(0.0, 5.0),
        "m/s, the speed at and above which the margin is the full safety_margin");
  d.add("control_period", &PlannerParams::control_period, kDefaults.control_period, Range::positive(),
        "s, planning cycle; the dynamic window is what the limits reach in one period");
  d.add("horizon", &PlannerParams::horizon, kDefaults.horizon, Range::positive(),
        "s, rollout length of each sampled trajectory");
  d.add("command_hold", &PlannerParams::command_hold, kDefaults.command_hold, Range::closed(0.0, 2.0),
        "s, how long the base keeps the last command if the planner stops sending (the base's cmd_vel "
        "timeout); a command is admissible only if holding it that long, then braking, is collision-free "
        "(0: the next command comes one control_period later)");
  d.add("path_step", &PlannerParams::path_step, kDefaults.path_step, Range::positive(),
        "m, arc length between checked rollout points (half of it is added to the radius)");
  d.add("samples_v", &PlannerParams::samples_v, kDefaults.samples_v, Range::closed(1, 201), "samples along v per window");
  d.add("samples_omega", &PlannerParams::samples_omega, kDefaults.samples_omega, Range::closed(1, 201), "samples along omega per window");
  d.add("focus_fraction", &PlannerParams::focus_fraction, kDefaults.focus_fraction, Range::openClosed(0.0, 1.0),
        "size of the focused window (around the desired command) relative to the dynamic window");
  d.add("focus_accept", &PlannerParams::focus_accept, kDefaults.focus_accept, Range::closed(0.0, 2.0),
        "also search the full window when the best focused sample is farther than this "
                    "(window-normalised) from the desired command").live();
  d.add("w_velocity", &PlannerParams::w_velocity, kDefaults.w_velocity, Range::closed(0.0, 10.0),
        "score weight: closeness to the desired command").live();
  d.add("w_progress", &PlannerParams::w_progress, kDefaults.w_progress, Range::closed(0.0, 10.0),
        "score weight: progress toward the goal").live();
  d.add("w_clearance", &PlannerParams::w_clearance, kDefaults.w_clearance, Range::closed(0.0, 10.0),
        "score weight: minimum clearance along the rollout").live();
  d.add("w_ttc", &PlannerParams::w_ttc, kDefaults.w_ttc, Range::closed(0.0, 10.0),
        "score weight: time to contact along the rollout").live();
  d.add("w_smoothness", &PlannerParams::w_smoothness, kDefaults.w_smoothness, Range::closed(0.0, 10.0),
        "score weight: small change from the current velocity").live();
  d.add("clearance_cap", &PlannerParams::clearance_cap, kDefaults.clearance_cap, Range::openClosed(0.0, 5.0),
        "m, clearance above the margin beyond which scores saturate").live();
  d.add("w_centring", &PlannerParams::w_centring, kDefaults.w_centring, Range::closed(0.0, 10.0),
        "score weight: the rollout's smallest clearance between safety_margin_min and safety_margin "
        "(a narrow gap is passed through its middle; 0 without a speed-scaled margin)").live();
  d.add("recovery_eps", &PlannerParams::recovery_eps, kDefaults.recovery_eps, Range::nonNegative(),
        "m, already inside the margin: admissible if the clearance never drops below min(margin, now - this) "
                    "and the rollout ends no closer than now");
  d.add("recovery_min_clearance", &PlannerParams::recovery_min_clearance, kDefaults.recovery_min_clearance, Range::nonNegative(),
        "m, already inside the margin: hard clearance floor of every moving trajectory (and its stop)");
  d.add("w_recovery", &PlannerParams::w_recovery, kDefaults.w_recovery, Range::closed(0.0, 10.0),
        "score weight (inside the margin only): clearance gained at the rollout's end").live();
  d.add("stop_distance", &PlannerParams::stop_distance, kDefaults.stop_distance, Range::nonNegative(),
        "m, e-stop: an obstacle this close to the footprint in the direction of motion zeroes the command");
  d.add("estop_braking", &PlannerParams::estop_braking, kDefaults.estop_braking,
        "add the braking distance at the current speed (and one period of travel) to stop_distance");
  d.add("estop_half_angle", &PlannerParams::estop_half_angle, kDefaults.estop_half_angle, Range::openClosed(0.0, M_PI),
        "rad, half-angle of the e-stop sector around the direction of motion");
  d.add("emergency_stop", &PlannerParams::emergency_stop, kDefaults.emergency_stop,
        "independent emergency stop (also on stale data); false only for ablations");
  d.add("obstacle_timeout", &PlannerParams::obstacle_timeout, kDefaults.obstacle_timeout, Range::positive(),
        "s, obstacle data older than this is stale");
  d.add("odom_timeout", &PlannerParams::odom_timeout, kDefaults.odom_timeout, Range::positive(),
        "s, odometry older than this is stale");
  d.add("request_timeout", &PlannerParams::request_timeout, kDefaults.request_timeout, Range::positive(),
        "s, a request (cmd_request / local_goal) older than this is ignored (brake to stop)");
  d.add("goal_tolerance", &PlannerParams::goal_tolerance, kDefaults.goal_tolerance, Range::positive(),
        "m, goal reached radius");
  d.add("yaw_tolerance", &PlannerParams::yaw_tolerance, kDefaults.yaw_tolerance, Range::positive(),
        "rad, goal yaw tolerance (goal yaw optional)");
  d.add("goal_k_v", &PlannerParams::goal_k_v, kDefaults.goal_k_v, Range::openClosed(0.0, 10.0),
        "1/s, goal controller gain distance -> v").live();
  d.add("goal_k_omega", &PlannerParams::goal_k_omega, kDefaults.goal_k_omega, Range::openClosed(0.0, 20.0),
        "1/s, goal controller gain heading error -> omega").live();
  d.add("goal_max_v", &PlannerParams::goal_max_v, kDefaults.goal_max_v, Range::openClosed(0.0, 5.0),
        "m/s, speed cap of the goal controller (also <= max_v)").live();
  d.add("goal_decel", &PlannerParams::goal_decel, kDefaults.goal_decel, Range::openClosed(0.0, 10.0),
        "m/s^2, comfortable deceleration for arriving at a goal").live();
  d.add("grid_resolution", &PlannerParams::grid_resolution, kDefaults.grid_resolution, Range::closed(0.01, 0.2),
        "m, cell of the distance transform (a lower bound; exact point distances decide near the margin)");
  d.add("nav_resolution", &PlannerParams::nav_resolution, kDefaults.nav_resolution, Range::closed(0.02, 0.5),
        "m, cell of the navigation function (Dijkstra toward the goal over the local grid)");
  d.add("nav_extent", &PlannerParams::nav_extent, kDefaults.nav_extent, Range::closed(1.0, 20.0),
        "m, half-size of the navigation grid (anchored in odom)");
  d.add("nav_recenter", &PlannerParams::nav_recenter, kDefaults.nav_recenter, Range::positive(),
        "m, the navigation grid is re-centred on the robot after this much motion");
  d.add("nav_buffer", &PlannerParams::nav_buffer, kDefaults.nav_buffer, Range::positive(),
        "m, the path prefers this much room beyond the margin");
  d.add("nav_near_cost", &PlannerParams::nav_near_cost, kDefaults.nav_near_cost, Range::nonNegative(),
        "extra path cost factor at the margin, falling linearly to 0 at nav_buffer");
  d.add("goal_snap_radius", &PlannerParams::goal_snap_radius, kDefaults.goal_snap_radius, Range::nonNegative(),
        "m, a goal closer to an obstacle than the inflated footprint (a person behind a desk, beside a "
                    "wall) is reached at the free cells within this radius of it (0 = drive into the penalty zone)");
  d.add("nav_people_radius", &PlannerParams::nav_people_radius, kDefaults.nav_people_radius, Range::closed(0.0, 1.5),
        "m, obstacle points this close to a detected person (people topics) do not block the "
                    "navigation function: a person in a doorway steps aside, the path need not go round the "
                    "building; rollouts and the e-stop still keep the margin to them (0 = people block the path "
                    "like furniture)");
  d.add("nav_people_cost", &PlannerParams::nav_people_cost, kDefaults.nav_people_cost, Range::closed(1.0, 20.0),
        "path cost factor of the cells that only people block (1 = free, 20 = an obstacle)");
  d.add("nav_people_goal_radius", &PlannerParams::nav_people_goal_radius, kDefaults.nav_people_goal_radius, Range::nonNegative(),
        "m, a detected person this close to the local goal (the followed target, whom the goal stands "
                    "short of) still blocks the navigation function, so the robot stops short of them");
  d.add("people_predict_decel", &PlannerParams::people_predict_decel, kDefaults.people_predict_decel, Range::offOrClosed(0.5, 20.0),
        "m/s^2, walking people in the rollouts: the obstacle points of a detected person moving faster "
                    "than people_min_speed move with them, braking at this rate (the worst case of the person "
                    "stopping now); the e-stop credits them the same braking distance (0 = people are static "
                    "obstacles)");
  d.add("people_predict_approaching_only", &PlannerParams::people_predict_approaching_only, kDefaults.people_predict_approaching_only,
        "with people_predict_decel > 0: only people walking toward the robot move in the rollouts; "
                        "people walking away stay static obstacles (never credited the distance they walk on)");
  d.add("people_motion_radius", &PlannerParams::people_motion_radius, kDefaults.people_motion_radius, Range::closed(0.1, 1.0),
        "m, obstacle points this close to a walking person's centre belong to them");
  d.add("people_min_speed", &PlannerParams::people_min_speed, kDefaults.people_min_speed, Range::nonNegative(),
        "m/s, slower people stay static obstacles");
  d.add("people_velocity_window", &PlannerParams::people_velocity_window, kDefaults.people_velocity_window, Range::closed(0.1, 3.0),
        "s of detections a person's velocity is fitted over (least squares)");
  d.add("people_stop_window", &PlannerParams::people_stop_window, kDefaults.people_stop_window, Range::offOrClosed(0.05, 1.0),
        "s, with people_predict_decel > 0: a walking person is credited at most the speed their "
                    "detections of the last people_stop_window seconds confirm along the fitted direction, so a "
                    "person who stops is static within a few frames (0 = off: the people_velocity_window fit alone)");
  d.add("people_max_speed", &PlannerParams::people_max_speed, kDefaults.people_max_speed, Range::positive(),
        "m/s, a faster velocity estimate is an association error: the person stays static");
  d.add("lookahead", &PlannerParams::lookahead, kDefaults.lookahead, Range::openClosed(0.0, 4.0),
        "m, the goal controller steers toward the point this far along the planned path").live();
  d.add("max_request", &PlannerParams::max_request, kDefaults.max_request, Range::positive(),
        "requests with |v| or |omega| above this (or non-finite) are rejected, smaller ones clamped");
  d.add("intervention_tol_v", &PlannerParams::intervention_tol_v, kDefaults.intervention_tol_v, Range::nonNegative(),
        "m/s, output farther than this from the nominal command counts as an intervention");
  d.add("intervention_tol_omega", &PlannerParams::intervention_tol_omega, kDefaults.intervention_tol_omega, Range::nonNegative(),
        "rad/s, same for omega");
  d.add("rotate_in_place", &PlannerParams::rotate_in_place, kDefaults.rotate_in_place,
        "when nothing is admissible and the robot is stopped, rotate toward the request");
  d.add("mode", &PlannerParams::mode, modeName(kDefaults.mode),
        {{"safer", PlannerMode::SAFER}, {"passthrough", PlannerMode::PASSTHROUGH}},
        "'safer' (dynamic window with braking constraints) or 'passthrough' "
                                           "(ablation w/o path planning: request clamped to the limits)");
}

std::string crossCheck(const PlannerParams& p) {
  if (p.nav_recenter >= p.nav_extent)
    return "nav_recenter must be smaller than nav_extent";
  if (p.control_period >= p.horizon)
    return "control_period must be shorter than horizon";
  if (p.stop_distance >= p.safety_margin && p.safety_margin > 0 && p.mode == PlannerMode::SAFER)
    return "stop_distance must be smaller than safety_margin (the planner keeps the margin, "
           "the e-stop is the last resort inside it)";
  if (p.safety_margin_min > p.safety_margin && p.mode == PlannerMode::SAFER)
    return "safety_margin_min must not exceed safety_margin (the margin rises with speed to safety_margin)";
  if (p.people_stop_window > p.people_velocity_window)
    return "people_stop_window must not exceed people_velocity_window (the detections kept)";
  return "";
}
}  // namespace

std::string modeName(PlannerMode m) { return m == PlannerMode::SAFER ? "safer" : "passthrough"; }

const hf_param_check::Declarations<PlannerParams>& plannerDeclarations() {
  static const hf_param_check::Declarations<PlannerParams> table = [] {
    hf_param_check::Declarations<PlannerParams> d("hf_local_planner");
    declare(d);
    d.check(crossCheck);
    return d;
  }();
  return table;
}

PlannerParams parseParams(const ParamMap& values, const std::string& where) {
  return plannerDeclarations().load(values, where);
}

ParamMap toMap(const PlannerParams& p) { return plannerDeclarations().toMap(p); }

}  // namespace hf_local_planner
