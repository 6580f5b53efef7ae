#include <hf_param_check/closest_key.h>
#include "hf_local_planner/params.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <sstream>

namespace hf_local_planner {
namespace {

struct Entry {
  ParamInfo info;
  // Apply a value (already type-checked) to the params; returns "" or a range error description.
  std::function<std::string(PlannerParams&, const ParamValue&)> set;
  std::function<ParamValue(const PlannerParams&)> get;
};

std::string fmt(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

bool finite_pos(double x) { return std::isfinite(x) && x > 0; }
bool finite_nonneg(double x) { return std::isfinite(x) && x >= 0; }

Entry dbl(const std::string& name, double PlannerParams::*m, const std::string& doc,
          std::function<bool(double)> check, const std::string& check_doc) {
  PlannerParams d;
  Entry e;
  e.info = {name, "double", fmt(d.*m), doc};
  e.set = [m, check, check_doc](PlannerParams& p, const ParamValue& v) -> std::string {
    double x = std::holds_alternative<int>(v) ? static_cast<double>(std::get<int>(v)) : std::get<double>(v);
    if (!check(x)) return check_doc;
    p.*m = x;
    return "";
  };
  e.get = [m](const PlannerParams& p) -> ParamValue { return p.*m; };
  return e;
}

Entry lim(const std::string& name, double Limits::*m, const std::string& doc,
          std::function<bool(double)> check, const std::string& check_doc) {
  PlannerParams d;
  Entry e;
  e.info = {name, "double", fmt(d.limits.*m), doc};
  e.set = [m, check, check_doc](PlannerParams& p, const ParamValue& v) -> std::string {
    double x = std::holds_alternative<int>(v) ? static_cast<double>(std::get<int>(v)) : std::get<double>(v);
    if (!check(x)) return check_doc;
    p.limits.*m = x;
    return "";
  };
  e.get = [m](const PlannerParams& p) -> ParamValue { return p.limits.*m; };
  return e;
}

Entry integer(const std::string& name, int PlannerParams::*m, const std::string& doc, int lo, int hi) {
  PlannerParams d;
  Entry e;
  e.info = {name, "int", std::to_string(d.*m), doc};
  e.set = [m, lo, hi](PlannerParams& p, const ParamValue& v) -> std::string {
    int x = std::get<int>(v);
    if (x < lo || x > hi) return "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
    p.*m = x;
    return "";
  };
  e.get = [m](const PlannerParams& p) -> ParamValue { return p.*m; };
  return e;
}

Entry boolean(const std::string& name, bool PlannerParams::*m, const std::string& doc) {
  PlannerParams d;
  Entry e;
  e.info = {name, "bool", (d.*m) ? "true" : "false", doc};
  e.set = [m](PlannerParams& p, const ParamValue& v) -> std::string {
    p.*m = std::get<bool>(v);
    return "";
  };
  e.get = [m](const PlannerParams& p) -> ParamValue { return p.*m; };
  return e;
}

const std::vector<Entry>& entries() {
  static const std::vector<Entry> table = [] {
    auto pos = [](double x) { return finite_pos(x); };
    auto nonneg = [](double x) { return finite_nonneg(x); };
    const std::string P = "must be finite and > 0", N = "must be finite and >= 0";
    std::vector<Entry> t;
    t.push_back(lim("max_v", &Limits::max_v, "m/s, highest forward speed (robot.yaml robot/limits/max_v)", pos, P));
    t.push_back(lim("min_v", &Limits::min_v, "m/s, lowest (reverse) speed, <= 0 (robot.yaml)",
                    [](double x) { return std::isfinite(x) && x <= 0; }, "must be finite and <= 0"));
    t.push_back(lim("max_omega", &Limits::max_omega, "rad/s, highest turn rate (robot.yaml)", pos, P));
    t.push_back(lim("max_acc", &Limits::max_acc, "m/s^2, highest acceleration (robot.yaml)", pos, P));
    t.push_back(lim("max_dec", &Limits::max_dec, "m/s^2, braking deceleration (robot.yaml)", pos, P));
    t.push_back(lim("max_alpha", &Limits::max_alpha, "rad/s^2, highest angular acceleration (robot.yaml)", pos, P));
    t.push_back(dbl("footprint_radius", &PlannerParams::footprint_radius, "m, circular footprint (robot.yaml)", pos, P));
    t.push_back(dbl("safety_margin", &PlannerParams::safety_margin,
                    "m, footprint inflation: no admissible trajectory (incl. its braking) comes closer", nonneg, N));
    t.push_back(dbl("control_period", &PlannerParams::control_period,
                    "s, planning cycle; the dynamic window is what the limits reach in one period", pos, P));
    t.push_back(dbl("horizon", &PlannerParams::horizon, "s, rollout length of each sampled trajectory", pos, P));
    t.push_back(dbl("path_step", &PlannerParams::path_step,
                    "m, arc length between checked rollout points (half of it is added to the radius)", pos, P));
    t.push_back(integer("samples_v", &PlannerParams::samples_v, "samples along v per window", 1, 201));
    t.push_back(integer("samples_omega", &PlannerParams::samples_omega, "samples along omega per window", 1, 201));
    t.push_back(dbl("focus_fraction", &PlannerParams::focus_fraction,
                    "size of the focused window (around the desired command) relative to the dynamic window",
                    [](double x) { return std::isfinite(x) && x > 0 && x <= 1; }, "must be in (0, 1]"));
    t.push_back(dbl("focus_accept", &PlannerParams::focus_accept,
                    "also search the full window when the best focused sample is farther than this "
                    "(window-normalised) from the desired command", nonneg, N));
    t.push_back(dbl("w_velocity", &PlannerParams::w_velocity, "score weight: closeness to the desired command", nonneg, N));
    t.push_back(dbl("w_progress", &PlannerParams::w_progress, "score weight: progress toward the goal", nonneg, N));
    t.push_back(dbl("w_clearance", &PlannerParams::w_clearance, "score weight: minimum clearance along the rollout", nonneg, N));
    t.push_back(dbl("w_ttc", &PlannerParams::w_ttc, "score weight: time to contact along the rollout", nonneg, N));
    t.push_back(dbl("w_smoothness", &PlannerParams::w_smoothness, "score weight: small change from the current velocity", nonneg, N));
    t.push_back(dbl("clearance_cap", &PlannerParams::clearance_cap, "m, clearance above the margin beyond which scores saturate", pos, P));
    t.push_back(dbl("recovery_eps", &PlannerParams::recovery_eps,
                    "m, already inside the margin: admissible if the clearance never drops below min(margin, now - this) "
                    "and the rollout ends no closer than now", nonneg, N));
    t.push_back(dbl("recovery_min_clearance", &PlannerParams::recovery_min_clearance,
                    "m, already inside the margin: hard clearance floor of every moving trajectory (and its stop)", nonneg, N));
    t.push_back(dbl("w_recovery", &PlannerParams::w_recovery,
                    "score weight (inside the margin only): clearance gained at the rollout's end", nonneg, N));
    t.push_back(dbl("stop_distance", &PlannerParams::stop_distance,
                    "m, e-stop: an obstacle this close to the footprint in the direction of motion zeroes the command", nonneg, N));
    t.push_back(boolean("estop_braking", &PlannerParams::estop_braking,
                        "add the braking distance at the current speed (and one period of travel) to stop_distance"));
    t.push_back(dbl("estop_half_angle", &PlannerParams::estop_half_angle,
                    "rad, half-angle of the e-stop sector around the direction of motion",
                    [](double x) { return std::isfinite(x) && x > 0 && x <= M_PI; }, "must be in (0, pi]"));
    t.push_back(boolean("emergency_stop", &PlannerParams::emergency_stop,
                        "independent emergency stop (also on stale data); false only for ablations"));
    t.push_back(dbl("obstacle_timeout", &PlannerParams::obstacle_timeout, "s, obstacle data older than this is stale", pos, P));
    t.push_back(dbl("odom_timeout", &PlannerParams::odom_timeout, "s, odometry older than this is stale", pos, P));
    t.push_back(dbl("request_timeout", &PlannerParams::request_timeout,
                    "s, a request (cmd_request / local_goal) older than this is ignored (brake to stop)", pos, P));
    t.push_back(dbl("goal_tolerance", &PlannerParams::goal_tolerance, "m, goal reached radius", pos, P));
    t.push_back(dbl("yaw_tolerance", &PlannerParams::yaw_tolerance, "rad, goal yaw tolerance (goal yaw optional)", pos, P));
    t.push_back(dbl("goal_k_v", &PlannerParams::goal_k_v, "1/s, goal controller gain distance -> v", pos, P));
    t.push_back(dbl("goal_k_omega", &PlannerParams::goal_k_omega, "1/s, goal controller gain heading error -> omega", pos, P));
    t.push_back(dbl("goal_max_v", &PlannerParams::goal_max_v, "m/s, speed cap of the goal controller (also <= max_v)", pos, P));
    t.push_back(dbl("goal_decel", &PlannerParams::goal_decel, "m/s^2, comfortable deceleration for arriving at a goal", pos, P));
    t.push_back(dbl("grid_resolution", &PlannerParams::grid_resolution,
                    "m, cell of the distance transform (a lower bound; exact point distances decide near the margin)",
                    [](double x) { return std::isfinite(x) && x >= 0.01 && x <= 0.2; }, "must be in [0.01, 0.2]"));
    t.push_back(dbl("nav_resolution", &PlannerParams::nav_resolution,
                    "m, cell of the navigation function (Dijkstra toward the goal over the local grid)",
                    [](double x) { return std::isfinite(x) && x >= 0.02 && x <= 0.5; }, "must be in [0.02, 0.5]"));
    t.push_back(dbl("nav_extent", &PlannerParams::nav_extent, "m, half-size of the navigation grid (anchored in odom)",
                    [](double x) { return std::isfinite(x) && x >= 1.0 && x <= 20.0; }, "must be in [1, 20]"));
    t.push_back(dbl("nav_recenter", &PlannerParams::nav_recenter,
                    "m, the navigation grid is re-centred on the robot after this much motion", pos, P));
    t.push_back(dbl("nav_buffer", &PlannerParams::nav_buffer,
                    "m, the path prefers this much room beyond the margin", pos, P));
    t.push_back(dbl("nav_near_cost", &PlannerParams::nav_near_cost,
                    "extra path cost factor at the margin, falling linearly to 0 at nav_buffer", nonneg, N));
    t.push_back(dbl("goal_snap_radius", &PlannerParams::goal_snap_radius,
                    "m, a goal closer to an obstacle than the inflated footprint (a person behind a desk, beside a "
                    "wall) is reached at the free cells within this radius of it (0 = drive into the penalty zone)",
                    nonneg, N));
    t.push_back(dbl("nav_people_radius", &PlannerParams::nav_people_radius,
                    "m, obstacle points this close to a detected person (people topics) do not block the "
                    "navigation function: a person in a doorway steps aside, the path need not go round the "
                    "building; rollouts and the e-stop still keep the margin to them (0 = people block the path "
                    "like furniture)",
                    [](double x) { return std::isfinite(x) && x >= 0.0 && x <= 1.5; }, "must be in [0, 1.5]"));
    t.push_back(dbl("nav_people_cost", &PlannerParams::nav_people_cost,
                    "path cost factor of the cells that only people block (1 = free, 20 = an obstacle)",
                    [](double x) { return std::isfinite(x) && x >= 1.0 && x <= 20.0; }, "must be in [1, 20]"));
    t.push_back(dbl("nav_people_goal_radius", &PlannerParams::nav_people_goal_radius,
                    "m, a detected person this close to the local goal (the followed target, whom the goal stands "
                    "short of) still blocks the navigation function, so the robot stops short of them",
                    nonneg, N));
    t.push_back(dbl("people_predict_decel", &PlannerParams::people_predict_decel,
                    "m/s^2, walking people in the rollouts: the obstacle points of a detected person moving faster "
                    "than people_min_speed move with them, braking at this rate (the worst case of the person "
                    "stopping now); the e-stop credits them the same braking distance (0 = people are static "
                    "obstacles)",
                    [](double x) { return std::isfinite(x) && (x == 0.0 || (x >= 0.5 && x <= 20.0)); },
                    "must be 0 (off) or in [0.5, 20]"));
    t.push_back(boolean("people_predict_approaching_only", &PlannerParams::people_predict_approaching_only,
                        "with people_predict_decel > 0: only people walking toward the robot move in the rollouts; "
                        "people walking away stay static obstacles (never credited the distance they walk on)"));
    t.push_back(dbl("people_motion_radius", &PlannerParams::people_motion_radius,
                    "m, obstacle points this close to a walking person's centre belong to them",
                    [](double x) { return std::isfinite(x) && x >= 0.1 && x <= 1.0; }, "must be in [0.1, 1]"));
    t.push_back(dbl("people_min_speed", &PlannerParams::people_min_speed,
                    "m/s, slower people stay static obstacles", nonneg, N));
    t.push_back(dbl("people_velocity_window", &PlannerParams::people_velocity_window,
                    "s of detections a person's velocity is fitted over (least squares)",
                    [](double x) { return std::isfinite(x) && x >= 0.1 && x <= 3.0; }, "must be in [0.1, 3]"));
    t.push_back(dbl("people_stop_window", &PlannerParams::people_stop_window,
                    "s, with people_predict_decel > 0: a walking person is credited at most the speed their "
                    "detections of the last people_stop_window seconds confirm along the fitted direction, so a "
                    "person who stops is static within a few frames (0 = off: the people_velocity_window fit alone)",
                    [](double x) { return std::isfinite(x) && (x == 0.0 || (x >= 0.05 && x <= 1.0)); },
                    "must be 0 (off) or in [0.05, 1]"));
    t.push_back(dbl("people_max_speed", &PlannerParams::people_max_speed,
                    "m/s, a faster velocity estimate is an association error: the person stays static", pos, P));
    t.push_back(dbl("lookahead", &PlannerParams::lookahead,
                    "m, the goal controller steers toward the point this far along the planned path", pos, P));
    t.push_back(dbl("max_request", &PlannerParams::max_request,
                    "requests with |v| or |omega| above this (or non-finite) are rejected, smaller ones clamped", pos, P));
    t.push_back(dbl("intervention_tol_v", &PlannerParams::intervention_tol_v,
                    "m/s, output farther than this from the nominal command counts as an intervention", nonneg, N));
    t.push_back(dbl("intervention_tol_omega", &PlannerParams::intervention_tol_omega,
                    "rad/s, same for omega", nonneg, N));
    t.push_back(boolean("rotate_in_place", &PlannerParams::rotate_in_place,
                        "when nothing is admissible and the robot is stopped, rotate toward the request"));
    {
      Entry e;
      e.info = {"mode", "string", "safer", "'safer' (dynamic window with braking constraints) or 'passthrough' "
                                           "(ablation w/o path planning: request clamped to the limits)"};
      e.set = [](PlannerParams& p, const ParamValue& v) -> std::string {
        const std::string& s = std::get<std::string>(v);
        if (s == "safer") p.mode = PlannerMode::SAFER;
        else if (s == "passthrough") p.mode = PlannerMode::PASSTHROUGH;
        else return "must be 'safer' or 'passthrough'";
        return "";
      };
      e.get = [](const PlannerParams& p) -> ParamValue { return modeName(p.mode); };
      t.push_back(e);
    }
    return t;
  }();
  return table;
}


std::string type_of(const ParamValue& v) {
  if (std::holds_alternative<bool>(v)) return "bool";
  if (std::holds_alternative<int>(v)) return "int";
  if (std::holds_alternative<double>(v)) return "double";
  return "string";
}

}  // namespace

std::string modeName(PlannerMode m) { return m == PlannerMode::SAFER ? "safer" : "passthrough"; }

std::string closestKey(const std::string& key, const std::vector<std::string>& known) {
  return hf_param_check::closestKey(key, known);
}

const std::vector<ParamInfo>& paramInfos() {
  static const std::vector<ParamInfo> infos = [] {
    std::vector<ParamInfo> v;
    for (const auto& e : entries()) v.push_back(e.info);
    return v;
  }();
  return infos;
}

PlannerParams parseParams(const ParamMap& values, const std::string& where) {
  const std::string prefix = where.empty() ? "" : where + ": ";
  std::vector<std::string> known;
  for (const auto& e : entries()) known.push_back(e.info.name);
  std::vector<std::string> unknown;
  for (const auto& kv : values)
    if (std::find(known.begin(), known.end(), kv.first) == known.end()) unknown.push_back(kv.first);
  if (!unknown.empty()) {
    std::string msg = prefix + "unknown parameter(s): ";
    for (size_t i = 0; i < unknown.size(); ++i) {
      if (i) msg += ", ";
      msg += unknown[i];
      std::string c = closestKey(unknown[i], known);
      if (!c.empty()) msg += " (did you mean '" + c + "'?)";
    }
    throw ParamError(msg);
  }
  PlannerParams p;
  for (const auto& e : entries()) {
    auto it = values.find(e.info.name);
    if (it == values.end()) continue;
    const ParamValue& v = it->second;
    const std::string t = type_of(v);
    bool ok = (t == e.info.type) || (e.info.type == "double" && t == "int");
    if (!ok) throw ParamError(prefix + e.info.name + " must be " + e.info.type + ", got " + t);
    std::string err = e.set(p, v);
    if (!err.empty()) {
      std::string shown;
      if (t == "double") shown = fmt(std::get<double>(v));
      else if (t == "int") shown = std::to_string(std::get<int>(v));
      else if (t == "string") shown = "'" + std::get<std::string>(v) + "'";
      else shown = std::get<bool>(v) ? "true" : "false";
      throw ParamError(prefix + e.info.name + "=" + shown + " is invalid (" + err + ")");
    }
  }
  // Cross-parameter consistency.
  if (p.nav_recenter >= p.nav_extent)
    throw ParamError(prefix + "nav_recenter must be smaller than nav_extent");
  if (p.control_period >= p.horizon)
    throw ParamError(prefix + "control_period must be shorter than horizon");
  if (p.stop_distance >= p.safety_margin && p.safety_margin > 0 && p.mode == PlannerMode::SAFER)
    throw ParamError(prefix + "stop_distance must be smaller than safety_margin (the planner keeps the margin, "
                              "the e-stop is the last resort inside it)");
  if (p.people_stop_window > p.people_velocity_window)
    throw ParamError(prefix + "people_stop_window must not exceed people_velocity_window (the detections kept)");
  return p;
}

ParamMap toMap(const PlannerParams& p) {
  ParamMap m;
  for (const auto& e : entries()) m[e.info.name] = e.get(p);
  return m;
}

}  // namespace hf_local_planner
