#include "hf_local_planner/trajectory_generator.h"

#include <algorithm>
#include <cmath>

namespace hf_local_planner {
namespace {
double toward(double x, double target, double step) {
  if (x < target) return std::min(x + step, target);
  return std::max(x - step, target);
}
}  // namespace

Window TrajectoryGenerator::dynamicWindow(double v, double omega) const {
  const Limits& L = p_.limits;
  const double dt = p_.control_period;
  Window w;
  // v: braking (toward zero) at max_dec, speeding up (away from zero) at max_acc; a sign change
  // first brakes to zero then accelerates for the remaining time.
  auto reach = [&](double v0, double dir) {  // extreme v reachable in direction dir (+1 / -1)
    if (v0 * dir >= 0) return v0 + dir * L.max_acc * dt;  // speeding up (or from 0)
    const double t_stop = std::fabs(v0) / L.max_dec;
    if (t_stop >= dt) return v0 + dir * L.max_dec * dt;
    return dir * L.max_acc * (dt - t_stop);
  };
  w.v_hi = std::min(reach(v, +1.0), L.max_v);
  w.v_lo = std::max(reach(v, -1.0), L.min_v);
  if (w.v_lo > w.v_hi) {  // measured speed beyond the limits: the velocity limit wins
    const double c = clamp(v, L.min_v, L.max_v);
    w.v_lo = w.v_hi = c;
  }
  w.w_hi = std::min(omega + L.max_alpha * dt, L.max_omega);
  w.w_lo = std::max(omega - L.max_alpha * dt, -L.max_omega);
  if (w.w_lo > w.w_hi) {
    const double c = clamp(omega, -L.max_omega, L.max_omega);
    w.w_lo = w.w_hi = c;
  }
  return w;
}

double TrajectoryGenerator::brakingArc(double v, double omega) const {
  const double tb = std::max(std::fabs(v) / p_.limits.max_dec, std::fabs(omega) / p_.limits.max_alpha);
  return 0.5 * std::fabs(v) * tb;
}

Command TrajectoryGenerator::brake(const RobotState& s, double desired_omega, bool allow_rotate) const {
  const Limits& L = p_.limits;
  const double dt = p_.control_period;
  Command c;
  c.v = clamp(toward(s.v, 0.0, L.max_dec * dt), L.min_v, L.max_v);
  if (allow_rotate && p_.rotate_in_place && c.v == 0.0)
    c.omega = clamp(toward(s.omega, desired_omega, L.max_alpha * dt), -L.max_omega, L.max_omega);
  else
    c.omega = clamp(toward(s.omega, 0.0, L.max_alpha * dt), -L.max_omega, L.max_omega);
  return c;
}

Window TrajectoryGenerator::focusBox(const Window& W, double nv, double nw) const {
  const double wv = std::max(W.v_hi - W.v_lo, 1e-6), ww = std::max(W.w_hi - W.w_lo, 1e-6);
  const double fv = 0.5 * p_.focus_fraction * wv, fw = 0.5 * p_.focus_fraction * ww;
  Window b{nv - fv, nv + fv, nw - fw, nw + fw};
  // keep the focus box inside the window (shift, not shrink)
  auto shiftInside = [](double* lo, double* hi, double wlo, double whi) {
    if (*lo < wlo) {
      *hi += wlo - *lo;
      *lo = wlo;
    }
    if (*hi > whi) {
      *lo -= *hi - whi;
      *hi = whi;
    }
    *lo = std::max(*lo, wlo);
  };
  shiftInside(&b.v_lo, &b.v_hi, W.v_lo, W.v_hi);
  shiftInside(&b.w_lo, &b.w_hi, W.w_lo, W.w_hi);
  return b;
}

void TrajectoryGenerator::sampleBox(const Window& b, std::vector<Command>* out) const {
  const int nvs = p_.samples_v, nws = p_.samples_omega;
  for (int i = 0; i < nvs; ++i) {
    const double v = nvs == 1 ? 0.5 * (b.v_lo + b.v_hi) : b.v_lo + (b.v_hi - b.v_lo) * i / (nvs - 1);
    for (int j = 0; j < nws; ++j) {
      const double w = nws == 1 ? 0.5 * (b.w_lo + b.w_hi) : b.w_lo + (b.w_hi - b.w_lo) * j / (nws - 1);
      out->push_back({v, w});
    }
  }
}

RolloutStepper::RolloutStepper(const PlannerParams& params, const TrajectoryGenerator& gen, const RobotState& s,
                               double v, double omega)
    : p_(params), gen_(gen), v0_(s.v), w0_(s.omega), v_(v), omega_(omega), x_(s.x), y_(s.y), yaw_(s.yaw) {
  const double ramp_arc_est = 0.5 * (std::fabs(v0_) + std::fabs(v_)) * p_.control_period;
  n_ = std::max(2, static_cast<int>(std::ceil(ramp_arc_est / p_.path_step)));
}

void RolloutStepper::startHold() {
  const double T1 = p_.control_period;
  ramp_arc_ = arc_;
  // A crashed planner sends nothing: the base drives the last command until its own timeout, so the
  // command must stay collision-free for that blind stretch before the braking.
  const double blind = std::max(0.0, p_.command_hold - T1) * std::fabs(v_);
  stop_arc_ = ramp_arc_ + blind + gen_.brakingArc(v_, omega_);
  // pose at the horizon (constant (v, omega) after the ramp): what the score sees
  {
    const double tau = std::max(0.0, p_.horizon - T1), dth = omega_ * tau;
    const double chord = std::fabs(dth) > 1e-9 ? 2.0 * v_ / omega_ * std::sin(0.5 * dth) : v_ * tau;
    horizon_x_ = x_ + chord * std::cos(yaw_ + 0.5 * dth);
    horizon_y_ = y_ + chord * std::sin(yaw_ + 0.5 * dth);
  }
  const double speed = std::fabs(v_);
  if (stopped_) {
    phase_ = kDone;
    return;
  }
  if (!(speed > 1e-9)) {
    yaw_ += omega_ * (p_.horizon - T1);
    phase_ = kDone;
    return;
  }
  // constant (v, omega) until the horizon and at least past the stopping point
  const double need_arc = std::max(speed * (p_.horizon - T1), stop_arc_ - ramp_arc_ + p_.path_step);
  n_ = std::max(1, static_cast<int>(std::ceil(need_arc / p_.path_step)));
  i_ = 0;
  h_ = need_arc / speed / n_;
  dth_ = omega_ * h_;
  chord_ = std::fabs(dth_) > 1e-9 ? 2.0 * v_ / omega_ * std::sin(0.5 * dth_) : v_ * h_;
  ch_ = std::cos(0.5 * dth_);
  sh_ = std::sin(0.5 * dth_);
  cf_ = std::cos(dth_);
  sf_ = std::sin(dth_);
  hx_ = std::cos(yaw_);
  hy_ = std::sin(yaw_);
  step_ = speed * h_;
  phase_ = kHold;
}

void RolloutStepper::finish() {
  yaw_ = std::atan2(hy_, hx_);
  phase_ = kDone;
}

void RolloutStepper::stop() {
  if (phase_ == kRamp) stopped_ = true;
  else if (phase_ == kHold) finish();
}

}  // namespace hf_local_planner
