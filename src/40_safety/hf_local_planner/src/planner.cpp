#include "hf_local_planner/planner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

namespace hf_local_planner {
namespace {

double nowMs() {
  using namespace std::chrono;
  return duration<double, std::milli>(steady_clock::now().time_since_epoch()).count();
}

// Half side of the distance grid: every rollout (and its stopping arc) from anywhere within
// nav_recenter of the anchor, and the navigation grid.
double gridHalfSize(const PlannerParams& p, const TrajectoryGenerator& gen) {
  const double vmax = std::max(p.limits.max_v, -p.limits.min_v);
  const double reach = std::max(vmax * p.horizon, vmax * p.control_period + gen.brakingArc(vmax, p.limits.max_omega));
  return std::max(reach + p.inflatedRadius() + p.path_step + 2.0 * p.grid_resolution + p.nav_recenter,
                  p.nav_extent + p.nav_resolution);
}
}  // namespace

// The best rollout of one cycle's search so far.
struct Planner::Search {
  PlanStatus* st;
  double best_score = -kInf, best_dev = kInf;
  Command best{0, 0};
  bool nominal_ok = false;
};

Planner::Planner(const PlannerParams& params)
    : params_(params),
      generator_(params_),
      obstacles_(params_, gridHalfSize(params_, generator_)),
      people_(params_),
      walking_(params_),
      people_margin_(params_),
      people_free_(params_),
      navigation_(params_),
      nominal_(params_),
      checker_(params_, generator_),
      estop_(params_),
      tracking_critic_(params_),
      clearance_critic_(params_),
      centring_critic_(params_),
      progress_critic_(params_),
      recovery_critic_(params_),
      // the order of the terms in the score (reproducible to the last bit)
      critics_{&braking_critic_, &tracking_critic_, &clearance_critic_, &centring_critic_, &progress_critic_,
               &recovery_critic_} {}

PlanOutput Planner::plan(const RobotState& s, const Request& r, double now) {
  const double t0 = nowMs();
  PlanOutput out;
  PlanStatus& st = out.status;
  rollouts_.clear();
  chosen_ = -1;
  st.mode = r.kind == Request::GOAL ? MODE_GOAL : (r.kind == Request::VELOCITY ? MODE_VELOCITY : MODE_IDLE);
  if (params_.mode == PlannerMode::PASSTHROUGH) st.mode = MODE_PASSTHROUGH;
  if (rejectStaleInputs(s, now, &out)) return finish(out, t0);
  Command desired{0, 0};
  if (brakeWithoutRequest(s, r, now, &desired, &out)) return finish(out, t0);
  prepareWorld(s, r, now, &desired, &st);
  // Nominal command: the desired command limited to the dynamic window.
  const Window W = generator_.dynamicWindow(s.v, s.omega);
  st.nominal_v = clamp(desired.v, W.v_lo, W.v_hi);
  st.nominal_omega = clamp(desired.omega, W.w_lo, W.w_hi);
  if (params_.mode == PlannerMode::PASSTHROUGH) {
    out.v = st.nominal_v;
    out.omega = st.nominal_omega;
    st.admissible = true;  // not checked: that is the ablation
  } else {
    search(s, r, desired, W, &out);
  }
  applyEmergencyStop(s, &out);
  return finish(out, t0);
}

bool Planner::rejectStaleInputs(const RobotState& s, double now, PlanOutput* out) const {
  PlanStatus& st = out->status;
  // Odometry must be valid and fresh.
  if (!std::isfinite(s.x) || !std::isfinite(s.y) || !std::isfinite(s.yaw) || !std::isfinite(s.v) ||
      !std::isfinite(s.omega)) {
    st.emergency_stop = true;
    st.intervened = true;
    st.reason = "emergency stop: invalid (non-finite) odometry";
    return true;
  }
  const bool odom_stale = !std::isfinite(now) || !(std::fabs(now - s.stamp) <= params_.odom_timeout);
  const bool obst_stale = !obstacles_.fresh(now);
  // Exact clearance now (brute force, cheap for a few thousand points).
  st.min_clearance = (obstacles_.valid() ? DistanceGrid::exactDistance(s.x, s.y, obstacles_.points()) : kInf) -
                     params_.footprint_radius;
  if (!odom_stale && !obst_stale) return false;
  const std::string what =
      odom_stale ? (std::isfinite(s.stamp) ? formatReason("odometry stale (%.3f s old)", now - s.stamp) : "no odometry")
                 : (obstacles_.valid() ? formatReason("obstacle data stale (%.3f s old)", now - obstacles_.stamp())
                                       : "no obstacle data");
  st.intervened = true;
  if (params_.emergency_stop) {
    st.emergency_stop = true;
    st.reason = "emergency stop: " + what;
  } else {
    const Command b = generator_.brake(s, 0.0, false);
    out->v = b.v;
    out->omega = b.omega;
    st.reason = "braking: " + what + " (emergency stop disabled)";
  }
  return true;
}

bool Planner::brakeWithoutRequest(const RobotState& s, const Request& r, double now, Command* desired,
                                  PlanOutput* out) {
  // The request: fresh and valid, otherwise brake to a stop.
  PlanStatus& st = out->status;
  std::string why;
  bool have_request = false;
  if (r.kind != Request::NONE && !(std::fabs(now - r.stamp) <= params_.request_timeout)) {
    why = std::isfinite(r.stamp) ? formatReason("request stale (%.3f s old): braking to stop", now - r.stamp)
                                 : std::string("request without a valid stamp: braking to stop");
  } else {
    have_request = nominal_.desiredCommand(s, r, desired, &why);
    if (!have_request && r.kind != Request::NONE) why += ": braking to stop";
  }
  if (have_request) return false;
  st.mode = params_.mode == PlannerMode::PASSTHROUGH ? MODE_PASSTHROUGH : MODE_IDLE;
  const Command b = generator_.brake(s, 0.0, false);
  out->v = st.nominal_v = b.v;
  out->omega = st.nominal_omega = b.omega;
  st.reason = r.kind == Request::NONE ? "no request: braking to stop" : why;
  applyEmergencyStop(s, out);
  return true;
}

void Planner::prepareWorld(const RobotState& s, const Request& r, double now, Command* desired, PlanStatus* st) {
  nav_active_ = false;
  walking_.deactivate();
  people_margin_.deactivate();
  if (params_.mode != PlannerMode::SAFER) return;
  obstacles_.prepareGrid(s.x, s.y);
  walking_.prepare(now, s.x, s.y, people_, obstacles_);
  people_margin_.prepare(now, people_, obstacles_, walking_);
  nav_people_ = people_free_.prepare(now, r, people_, obstacles_);
  if (nav_people_) st->people = people_free_.people();
  const double d_goal = std::hypot(r.x - s.x, r.y - s.y);
  if (r.kind != Request::GOAL || !(d_goal > params_.goal_tolerance)) return;
  // Goal mode with path planning: steer toward a carrot on the navigation function's path.
  navigation_.build(r.x, r.y, obstacles_, nav_people_ ? &people_free_ : nullptr);
  nav_active_ = true;
  const Point2 c = navigation_.carrot(s.x, s.y, params_.lookahead);
  const double remaining = navigation_.value(s.x, s.y);
  if (std::hypot(c.x - s.x, c.y - s.y) > 0.5 * params_.nav_resolution)
    *desired = nominal_.goalController(s, c.x, c.y, std::min(remaining, d_goal + 2.0 * params_.lookahead));
  else if (navigation_.snapped())  // at the free cells next to a goal the robot cannot reach: stop, facing it
    *desired = nominal_.faceToward(s, r.x, r.y);
}

ClearanceField Planner::clearanceField() const {
  // walking people are discs moving along the rollout's time; the rest is static
  const PeopleMargin* people = people_margin_.active() ? &people_margin_ : nullptr;
  if (walking_.active()) return {&walking_.grid(), &walking_, people};
  return {&obstacles_.grid(), nullptr, people};
}

void Planner::search(const RobotState& s, const Request& r, const Command& desired, const Window& W,
                     PlanOutput* out) {
  // SAFER: focused search around the nominal command, full window as fallback.
  PlanStatus& st = out->status;
  const Command nominal{st.nominal_v, st.nominal_omega};
  // at the goal (within goal_tolerance) only the goal controller's (0, yaw correction) matters
  const bool goal = r.kind == Request::GOAL && std::hypot(r.x - s.x, r.y - s.y) > params_.goal_tolerance;
  const GoalDistance goal_distance(r, nav_active_ ? &navigation_ : nullptr);
  progress_critic_.setGoal(goal ? &goal_distance : nullptr, s.x, s.y);
  keep_samples_ = goal || record_;
  tracking_critic_.setTarget(nominal, W, s);
  // Recovery inside the margin: a direction of motion that the independent e-stop would veto (an
  // obstacle point within stop_distance ahead) is not admissible.
  bool block_fwd = false, block_rev = false;
  if (params_.emergency_stop) {
    const double Rc = params_.inflatedRadius() + kModelSlack;
    if (obstacles_.grid().segmentDistance(s.x, s.y, s.x, s.y, Rc + 0.5) < Rc) {
      const WalkingPeople* walking = walking_.active() ? &walking_ : nullptr;
      std::string unused;
      block_fwd = W.v_hi > 1e-6 && estop_.check(s, W.v_hi, s.omega, obstacles_.points(), walking, &unused);
      block_rev = W.v_lo < -1e-6 && estop_.check(s, W.v_lo, s.omega, obstacles_.points(), walking, &unused);
    }
  }
  braking_critic_.setBlockedDirections(block_fwd, block_rev);

  Search best{&st};
  consider(s, nominal, true, &best);
  samples_.clear();
  generator_.sampleBox(generator_.focusBox(W, nominal.v, nominal.omega), &samples_);
  for (const Command& c : samples_) consider(s, c, false, &best);
  if (st.admissible_count == 0 || best.best_dev > params_.focus_accept || force_full_) {
    st.fallback = true;
    samples_.clear();
    generator_.sampleBox(W, &samples_);
    samples_.push_back(generator_.brake(s, desired.omega, false));
    for (const Command& c : samples_) consider(s, c, false, &best);
  }
  choose(s, r, desired, best, out);
}

void Planner::consider(const RobotState& s, const Command& c, bool is_nominal, Search* search) {
  checker_.rollOut(s, c.v, c.omega, clearanceField(), &traj_, keep_samples_);
  if (record_) {
    rollouts_.push_back({c.v, c.omega, false, -kInf, {}});
    for (const auto& q : traj_.samples) rollouts_.back().points.push_back({q.x, q.y});
  }
  ++search->st->sampled;
  double score = 0.0;
  bool admissible = true;
  for (const TrajectoryCritic* critic : critics_)
    if (!critic->score(traj_, &score)) {
      admissible = false;
      break;
    }
  if (is_nominal) search->nominal_ok = admissible;
  if (!admissible) return;
  ++search->st->admissible_count;
  if (record_) {
    rollouts_.back().admissible = true;
    rollouts_.back().score = score;
  }
  if (score > search->best_score) {
    search->best_score = score;
    search->best = c;
    search->best_dev = tracking_critic_.deviation(c.v, c.omega);
    if (record_) chosen_ = static_cast<int>(rollouts_.size()) - 1;
  }
}

void Planner::choose(const RobotState& s, const Request& r, const Command& desired, const Search& search,
                     PlanOutput* out) const {
  PlanStatus& st = out->status;
  if (st.admissible_count > 0) {
    out->v = search.best.v;
    out->omega = search.best.omega;
    st.admissible = true;
    st.intervened = !search.nominal_ok || std::fabs(out->v - st.nominal_v) > params_.intervention_tol_v ||
                    std::fabs(out->omega - st.nominal_omega) > params_.intervention_tol_omega;
    if (st.intervened)
      st.reason = search.nominal_ok ? "adjusted for clearance" : "requested command not braking-feasible: adjusted";
  } else {
    // Nothing admissible: brake at the deceleration limit; rotate in place once stopped (a circular
    // footprint sweeps no new area while rotating).
    const bool in_contact = obstacles_.grid().distance(s.x, s.y) < params_.footprint_radius;
    const Command b = generator_.brake(s, desired.omega, !in_contact);
    out->v = b.v;
    out->omega = b.omega;
    st.admissible = false;
    st.intervened = true;
    st.reason = "no admissible trajectory: braking";
  }
  const bool goal = r.kind == Request::GOAL && std::hypot(r.x - s.x, r.y - s.y) > params_.goal_tolerance;
  if (r.kind == Request::GOAL && !goal && !st.intervened) st.reason = "goal reached";
}

void Planner::applyEmergencyStop(const RobotState& s, PlanOutput* out) const {
  // The independent emergency stop on the final command.
  std::string why;
  if (!params_.emergency_stop ||
      !estop_.check(s, out->v, out->omega, obstacles_.points(), walking_.active() ? &walking_ : nullptr, &why))
    return;
  out->v = out->omega = 0;
  out->status.emergency_stop = out->status.intervened = true;
  out->status.reason = why;
}

PlanOutput Planner::finish(PlanOutput out, double t0_ms) {
  if (out.status.intervened) ++interventions_;
  out.status.interventions = interventions_;
  out.status.cycle_ms = nowMs() - t0_ms;
  return out;
}

Planner::Evaluation Planner::evaluate(const RobotState& s, double v, double omega, const Request* goal,
                                      std::vector<Point2>* points) const {
  Evaluation e;
  checker_.rollOut(s, v, omega, clearanceField(), &e);
  e.admissible = BrakingFeasibilityCritic::canStop(e) && RecoveryCritic::endsNoCloser(e);
  if (goal && goal->kind == Request::GOAL)
    e.min_goal_dist = ProgressCritic::minGoalDistance(e, GoalDistance(*goal, nav_active_ ? &navigation_ : nullptr),
                                                      params_.horizon);
  if (points)
    for (const auto& q : e.samples) points->push_back({q.x, q.y});
  return e;
}

}  // namespace hf_local_planner
