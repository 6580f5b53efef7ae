// Trajectory generator: the dynamic window, the commands sampled in it, and the rollout of one command
// (a linear ramp from the measured velocity over one control period, then the command held until the
// horizon and at least past its stopping point).
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "hf_local_planner/params.h"
#include "hf_local_planner/types.h"

namespace hf_local_planner {

class TrajectoryGenerator {
 public:
  explicit TrajectoryGenerator(const PlannerParams& params) : p_(params) {}

  // Velocities reachable within one control period from (v, omega) under the limits.
  Window dynamicWindow(double v, double omega) const;
  // Braking distance (arc length) from (v, omega) at the limits, curvature preserved.
  double brakingArc(double v, double omega) const;
  // Braking at the deceleration limit; with allow_rotate (and rotate_in_place) a stopped robot turns toward
  // desired_omega (a circular footprint sweeps nothing new while rotating).
  Command brake(const RobotState& s, double desired_omega, bool allow_rotate) const;
  // The focus box around the nominal command (focus_fraction of the window, shifted inside it).
  Window focusBox(const Window& w, double nominal_v, double nominal_omega) const;
  // samples_v x samples_omega commands spread over the box (appended to *out).
  void sampleBox(const Window& box, std::vector<Command>* out) const;

 private:
  const PlannerParams& p_;
};

// One step of a rollout (RolloutStepper::next).
struct RolloutStep {
  double step;    // m of arc travelled in it
  double dtheta;  // rad turned in it
  double h;       // s it lasted
};

// Steps along the rollout of (v, omega) from s; the pose after each step is x(), y(), t().
class RolloutStepper {
 public:
  RolloutStepper(const PlannerParams& params, const TrajectoryGenerator& gen, const RobotState& s, double v,
                 double omega);
  // The next step (false: the rollout is over).
  bool next(RolloutStep* step);
  // Contact: the ramp (the command's first period) is completed, nothing beyond.
  void stop();
  double x() const { return x_; }
  double y() const { return y_; }
  double t() const { return t_; }
  double arc() const { return arc_; }
  bool inRamp() const { return phase_ == kRamp; }
  // Valid once the ramp is over: its arc, the arc needed to stop and the pose at the horizon.
  double rampArc() const { return ramp_arc_; }
  double stopArc() const { return stop_arc_; }
  double horizonX() const { return horizon_x_; }
  double horizonY() const { return horizon_y_; }
  // Heading at the end (valid once next() returned false).
  double yaw() const { return yaw_; }

 private:
  enum Phase { kRamp, kHold, kDone };
  void startHold();
  void finish();
  const PlannerParams& p_;
  const TrajectoryGenerator& gen_;
  double v0_, w0_, v_, omega_;
  Phase phase_ = kRamp;
  bool stopped_ = false;
  int i_ = 0, n_ = 0;
  double x_, y_, yaw_, arc_ = 0, t_ = 0;
  double ramp_arc_ = 0, stop_arc_ = 0, horizon_x_ = 0, horizon_y_ = 0;
  // the constant part: per-step chord, rotations and the heading as a unit vector
  double h_ = 0, dth_ = 0, chord_ = 0, ch_ = 0, sh_ = 0, cf_ = 0, sf_ = 0, hx_ = 0, hy_ = 0, step_ = 0;
};

// inline: called once per rollout step (the planner's innermost loop)
inline bool RolloutStepper::next(RolloutStep* st) {
  // the ramp's end is handled on the next call, so that a contact in its last step (stop()) is seen first
  if (phase_ == kRamp && i_ == n_) startHold();
  if (phase_ == kRamp) {
    // the linear ramp from the measured velocity to the command over one period
    const double T1 = p_.control_period;
    const double h = T1 / n_;
    const double fm = (i_ + 0.5) / n_;
    const double vm = v0_ + (v_ - v0_) * fm, wm = w0_ + (omega_ - w0_) * fm;
    const double dth = wm * h;
    const double chord = std::fabs(dth) > 1e-9 ? 2.0 * vm / wm * std::sin(0.5 * dth) : vm * h;
    x_ += chord * std::cos(yaw_ + 0.5 * dth);
    y_ += chord * std::sin(yaw_ + 0.5 * dth);
    yaw_ += dth;
    st->step = std::fabs(vm) * h;
    st->dtheta = dth;
    st->h = h;
    arc_ += st->step;
    t_ += h;
    ++i_;
    return true;
  }
  if (phase_ == kDone) return false;
  // direction of the chord = heading rotated by half the step angle
  const double mx = hx_ * ch_ - hy_ * sh_, my = hx_ * sh_ + hy_ * ch_;
  x_ += chord_ * mx;
  y_ += chord_ * my;
  const double nhx = hx_ * cf_ - hy_ * sf_, nhy = hx_ * sf_ + hy_ * cf_;
  hx_ = nhx;
  hy_ = nhy;
  arc_ += step_;
  t_ += h_;
  st->step = step_;
  st->dtheta = dth_;
  st->h = h_;
  if (++i_ == n_) finish();
  return true;
}

}  // namespace hf_local_planner
