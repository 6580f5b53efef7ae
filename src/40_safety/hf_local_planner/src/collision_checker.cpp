#include "hf_local_planner/collision_checker.h"

#include <algorithm>
#include <cmath>

#include "hf_local_planner/nominal_controller.h"

namespace hf_local_planner {

double ClearanceField::distanceNow(double x, double y, double limit, double t) const {
  double d = std::min(grid->segmentDistance(x, y, x, y, limit), walking ? walking->distance(x, y, t) : kInf);
  if (people) d = std::min(d, people->distance(x, y, limit));
  return d;
}

// The state of one rollout while it is checked step by step.
struct CollisionChecker::Walk {
  const ClearanceField& field;
  Trajectory* traj;
  double R, Rc, th;        // full inflated radius (clearance scores), checked radius, contact threshold
  double x, y, t;          // pose at the end of the current step
  double px, py, d_prev;   // the previous pose and its grid distance
  // the speed-scaled margin: the static points' contact threshold is th (at the rollout's speed); people
  // (walking discs, standing discs) keep the full margin, contact threshold thp
  bool split = false;      // people are checked apart from the static points
  double thp = 0;
};

namespace {
constexpr double kBandDip = 0.005;  // m, inside the speed's margin (outside the smallest): the ripple allowed

// Never plan to get closer than the margin. Already inside it (recovery): never closer than
// min(margin, now - recovery_eps) and never below the hard floor recovery_min_clearance; below the
// floor itself, never closer than now. The eps lets the robot move along an obstacle (the distance
// to sampled surface points ripples) instead of standing still inside the margin.
double contactThreshold(double Rc, double D0, double floor_d, double eps) {
  return std::min(Rc, std::max(D0 - eps, std::min(D0 - 1e-6, floor_d)));
}
}  // namespace

void CollisionChecker::rollOut(const RobotState& s, double v, double omega, const ClearanceField& field,
                               Trajectory* traj, bool keep_samples) const {
  const DistanceGrid& rg = *field.grid;
  Walk w{field, traj, p_.inflatedRadius(), 0, 0, s.x, s.y, 0, s.x, s.y, 0};
  const double floor_d = p_.footprint_radius + p_.recovery_min_clearance + kModelSlack;
  const double D0 = field.distanceNow(s.x, s.y, w.R + kModelSlack + 0.5, 0.0);
  // The margin of the rollout's highest speed (the measured one or the command) over its whole stopping
  // arc: the braking that ends it only gets slower, so the margin it keeps is never below that speed's.
  w.split = p_.speedScaledMargin();
  if (w.split) {
    const double Rcp = w.R + kModelSlack;
    const double Rcs = p_.footprint_radius + p_.marginAt(std::max(std::fabs(s.v), std::fabs(v))) + kModelSlack;
    const double D0s = rg.segmentDistance(s.x, s.y, s.x, s.y, Rcp + 0.5);
    double D0p = field.walking ? field.walking->distance(s.x, s.y, 0.0) : kInf;
    if (field.people) D0p = std::min(D0p, field.people->distance(s.x, s.y, Rcp + 0.5));
    // Static points. Already inside the margin of the rollout's speed but outside the smallest one (the
    // robot moved fast when an obstacle came into view, or it is braking next to a door jamb): a command
    // no faster than the clearance now allows may move along or away, never closer (a dip of kBandDip for
    // the ripple of sampled surfaces, and the rollout ends no closer: RecoveryCritic); a faster one is out
    // (contact now). So the robot never speeds up inside the margin its speed needs. Inside the smallest
    // margin the recovery rule (recovery_eps, the floor).
    const double Rc_min = p_.footprint_radius + p_.safety_margin_min + kModelSlack;
    w.Rc = Rcs;
    if (D0s >= Rcs)
      w.th = Rcs;
    else if (D0s >= Rc_min)
      w.th = std::fabs(v) <= p_.speedForMargin(D0s - p_.footprint_radius - kModelSlack) ? D0s - kBandDip : Rcs;
    else
      w.th = contactThreshold(Rcs, D0s, floor_d, p_.recovery_eps);
    w.thp = contactThreshold(Rcp, D0p, floor_d, p_.recovery_eps);
    traj->recovering = D0s < Rcs || D0p < Rcp;
  } else {
    w.Rc = w.R + kModelSlack;  // checked radius (slack for the base's ramp vs the model)
    w.th = contactThreshold(w.Rc, D0, floor_d, p_.recovery_eps);
    traj->recovering = D0 < w.Rc;
  }
  traj->v = v;
  traj->omega = omega;
  traj->samples.clear();
  traj->samples.push_back({s.x, s.y, 0.0});
  traj->clearance_now = D0;
  traj->contact = false;
  traj->contact_arc = kInf;
  traj->min_clearance = kInf;
  traj->time_to_contact = p_.horizon;
  traj->clearance_gain = traj->horizon_gain = 0;
  w.d_prev = rg.distance(s.x, s.y);

  RolloutStepper stepper(p_, gen_, s, v, omega);
  RolloutStep st;
  while (stepper.next(&st)) {
    w.x = stepper.x();
    w.y = stepper.y();
    w.t = stepper.t();
    traj->arc = stepper.arc();
    if (!(st.step > 0)) continue;
    checkStep(w, st.step, st.dtheta, st.h, keep_samples);
    // admissibility is decided; the path beyond contact is fiction (the ramp is the command's first period)
    if (traj->contact) stepper.stop();
  }
  traj->arc = stepper.arc();
  traj->stop_arc = stepper.stopArc();
  traj->horizon_x = stepper.horizonX();
  traj->horizon_y = stepper.horizonY();
  traj->end_x = stepper.x();
  traj->end_y = stepper.y();
  traj->end_t = stepper.t();
  traj->end_yaw = wrapAngle(stepper.yaw());
  w.x = traj->end_x;
  w.y = traj->end_y;
  w.t = traj->end_t;
  if (!std::isfinite(traj->min_clearance)) standingStill(w);
  if (traj->recovering) recovery(w);
}

void CollisionChecker::checkStep(Walk& w, double step, double dtheta, double h, bool keep) const {
  // The arc just travelled from (px, py) to (x, y): a Lipschitz lower bound from the distance transform
  // first, the exact point-to-chord distance (minus the arc's sagitta) when that is not conclusive.
  const DistanceGrid& rg = *w.field.grid;
  Trajectory& e = *w.traj;
  const double dk = rg.distance(w.x, w.y);
  if (!e.contact) {
    const double sagitta = 0.125 * step * std::fabs(dtheta);
    double dseg = std::min(dk, w.d_prev) - 0.5 * step;
    double dclear = dk;
    if (dseg < w.th) {
      dseg = rg.segmentDistance(w.px, w.py, w.x, w.y, w.th + 0.05) - sagitta;
      dclear = dseg;
    }
    // the people: in the static check (one margin) or apart (the full margin at every speed)
    double dp = kInf;
    if (w.field.walking) {  // the chord against the discs where they are at both ends of the step
      const WalkingPeople& m = *w.field.walking;
      dp = std::min(m.segmentDistance(w.px, w.py, w.x, w.y, w.t - h), m.segmentDistance(w.px, w.py, w.x, w.y, w.t)) -
           sagitta;
    }
    if (w.split && w.field.people)
      dp = std::min(dp, w.field.people->segmentDistance(w.px, w.py, w.x, w.y, step, w.thp + 0.05) - sagitta);
    bool hit = false;
    if (w.split) {
      e.min_clearance = std::min(e.min_clearance, std::min(dclear, dp) - w.R);
      hit = dseg < w.th || dp < w.thp;
    } else {
      dseg = std::min(dseg, dp);
      dclear = std::min(dclear, dp);
      e.min_clearance = std::min(e.min_clearance, dclear - w.R);
      hit = dseg < w.th;
    }
    if (hit) {
      e.contact = true;
      e.contact_arc = std::max(0.0, e.arc - step);
      // a slow rollout runs past the horizon (to its stopping point): contact after the horizon
      // scores like no contact, otherwise creeping toward an obstacle outscores every real motion
      e.time_to_contact = std::min(p_.horizon, std::max(0.0, w.t - h));
    }
  }
  if (keep) e.samples.push_back({w.x, w.y, w.t});
  w.d_prev = dk;
  w.px = w.x;
  w.py = w.y;
}

void CollisionChecker::standingStill(Walk& w) const {
  Trajectory& e = *w.traj;
  e.min_clearance = std::max(w.d_prev, std::min(e.clearance_now, w.R + kModelSlack + 0.5)) - w.R;
  if (!w.field.walking) return;
  // standing still while someone walks at the robot is no escape
  const double th = w.split ? w.thp : w.th;
  for (double tt = 0.1; tt <= p_.horizon + 1e-9; tt += 0.1) {
    const double dm = w.field.walking->distance(w.x, w.y, tt);
    e.min_clearance = std::min(e.min_clearance, dm - w.R);
    if (dm < th && !e.contact) {
      e.contact = true;
      e.contact_arc = 0;
      e.time_to_contact = tt;
    }
  }
}

void CollisionChecker::recovery(Walk& w) const {
  Trajectory& e = *w.traj;
  const double limit = w.R + kModelSlack + 0.5;  // as far as clearance_now was searched
  e.horizon_gain = w.field.distanceNow(e.horizon_x, e.horizon_y, limit, p_.horizon) - e.clearance_now;
  if (e.arc > 0) e.clearance_gain = w.field.distanceNow(w.x, w.y, limit, w.t) - e.clearance_now;
}

}  // namespace hf_local_planner
