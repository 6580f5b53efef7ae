#include "hf_local_planner/safety_sim.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <random>

namespace hf_local_planner {
namespace sim {
namespace {

double seg_dist(const Segment& s, double x, double y) {
  const double dx = s.x1 - s.x0, dy = s.y1 - s.y0;
  const double l2 = dx * dx + dy * dy;
  double u = l2 > 0 ? ((x - s.x0) * dx + (y - s.y0) * dy) / l2 : 0.0;
  u = std::min(1.0, std::max(0.0, u));
  return std::hypot(x - (s.x0 + u * dx), y - (s.y0 + u * dy));
}

bool person_at(const Scenario& sc, double t, double* px, double* py) {
  if (sc.person.empty()) return false;
  const auto& w = sc.person;
  if (t <= w.front().t) {
    *px = w.front().x;
    *py = w.front().y;
    return true;
  }
  for (size_t i = 1; i < w.size(); ++i) {
    if (t <= w[i].t) {
      const double f = (t - w[i - 1].t) / std::max(1e-9, w[i].t - w[i - 1].t);
      *px = w[i - 1].x + f * (w[i].x - w[i - 1].x);
      *py = w[i - 1].y + f * (w[i].y - w[i - 1].y);
      return true;
    }
  }
  *px = w.back().x;
  *py = w.back().y;
  return true;
}

void wall_with_door(std::vector<Segment>* walls, double x, double y_lo, double y_hi, double door_lo, double door_hi) {
  walls->push_back({x, y_lo, x, door_lo});
  walls->push_back({x, door_hi, x, y_hi});
}

double toward(double x, double target, double step) {
  if (x < target) return std::min(x + step, target);
  return std::max(x - step, target);
}

}  // namespace

double obstacle_distance(const Scenario& sc, double t, double x, double y) {
  double d = 1e9;
  for (const auto& s : sc.walls) d = std::min(d, seg_dist(s, x, y));
  for (const auto& c : sc.pillars) d = std::min(d, std::hypot(x - c.x, y - c.y) - c.r);
  double px, py;
  if (person_at(sc, t, &px, &py)) d = std::min(d, std::hypot(x - px, y - py) - sc.person_radius);
  return d;
}

std::vector<Point2> sample_points(const Scenario& sc, double t, double x, double y, double range, double spacing) {
  std::vector<Point2> pts;
  const double r2 = range * range;
  auto add = [&](double px, double py) {
    if ((px - x) * (px - x) + (py - y) * (py - y) <= r2) pts.push_back({px, py});
  };
  for (const auto& s : sc.walls) {
    const double len = std::hypot(s.x1 - s.x0, s.y1 - s.y0);
    const int n = std::max(1, static_cast<int>(std::ceil(len / spacing)));
    for (int i = 0; i <= n; ++i) add(s.x0 + (s.x1 - s.x0) * i / n, s.y0 + (s.y1 - s.y0) * i / n);
  }
  auto circle = [&](double cx, double cy, double r) {
    const int n = std::max(16, static_cast<int>(std::ceil(2 * M_PI * r / spacing)));
    for (int i = 0; i < n; ++i) add(cx + r * std::cos(2 * M_PI * i / n), cy + r * std::sin(2 * M_PI * i / n));
  };
  for (const auto& c : sc.pillars) circle(c.x, c.y, c.r);
  double px, py;
  if (person_at(sc, t, &px, &py)) circle(px, py, sc.person_radius);
  return pts;
}

std::string expect_name(Scenario::Expect e) { return e == Scenario::PASS ? "pass" : e == Scenario::STOP ? "stop" : "any"; }

PlannerParams loop_params() {
  PlannerParams p;
  p.goal_max_v = 1.0;
  return p;
}

std::vector<Scenario> scenarios() {
  std::vector<Scenario> out;
  using E = Scenario::Expect;
  auto both = [&](Scenario s, E vel, E goal, double gx, double gy, double pass_x) {
    Scenario v = s;
    v.name = s.name + "_velocity";
    v.kind = Request::VELOCITY;
    v.expect = vel;
    v.pass_x = pass_x;
    out.push_back(v);
    Scenario g = s;
    g.name = s.name + "_goal";
    g.kind = Request::GOAL;
    g.goal_x = gx;
    g.goal_y = gy;
    g.expect = goal;
    g.pass_x = pass_x;
    out.push_back(g);
  };
  {  // a long wall across the way, goal behind it: must stop in front
    Scenario s;
    s.name = "wall";
    s.walls.push_back({4.0, -10.0, 4.0, 10.0});
    s.duration = 8.0;
    both(s, E::STOP, E::STOP, 6.0, 0.0, 0.0);
  }
  {  // a wall at 60 degrees to the path (the goal variant may go around its end)
    Scenario s;
    s.name = "oblique_wall";
    s.walls.push_back({2.5, -3.0, 6.0, 3.0});
    s.duration = 10.0;
    both(s, E::STOP, E::ANY, 7.0, 0.0, 0.0);
  }
  {  // a 1.5 m doorway straight ahead
    Scenario s;
    s.name = "doorway";
    wall_with_door(&s.walls, 4.0, -10.0, 10.0, -0.75, 0.75);
    s.duration = 9.0;
    both(s, E::PASS, E::PASS, 8.0, 0.0, 6.0);
  }
  {  // a 1.3 m doorway (the narrowest door of the hf_sim worlds) in a 0.1 m thick wall, entered at an angle
    Scenario s;
    s.name = "narrow_doorway";
    for (double dx : {-0.05, 0.05}) wall_with_door(&s.walls, 4.0 + dx, -10.0, 10.0, -0.15, 1.15);
    s.start_y = -0.8;
    s.duration = 12.0;
    both(s, E::STOP, E::PASS, 7.0, 0.5, 6.0);
    s.name = "narrow_doorway_centred";  // the same door straight ahead: both variants pass
    s.start_y = 0.5;
    both(s, E::PASS, E::PASS, 7.0, 0.5, 6.0);
  }
  {  // a 1.5 m doorway offset to the left: the goal variant must steer through it, the velocity
     // variant (straight into the wall) must stop
    Scenario s;
    s.name = "offset_doorway";
    wall_with_door(&s.walls, 4.0, -10.0, 10.0, 0.6, 2.1);
    s.duration = 14.0;
    both(s, E::STOP, E::PASS, 8.0, 0.5, 6.0);
  }
  {  // pillars: one on the line, then a field of them
    Scenario s;
    s.name = "pillars";
    s.pillars = {{3.0, 0.0, 0.2}, {5.0, 1.0, 0.2}, {5.2, -0.9, 0.2}, {7.0, 0.2, 0.2}};
    s.duration = 16.0;
    both(s, E::ANY, E::PASS, 9.5, 0.0, 9.0);
  }
  {  // a corridor 1.7 m wide
    Scenario s;
    s.name = "corridor";
    s.walls = {{1.0, 0.85, 8.0, 0.85}, {1.0, -0.85, 8.0, -0.85}};
    s.duration = 10.0;
    both(s, E::PASS, E::PASS, 9.0, 0.0, 8.5);
  }
  {  // a person steps in front (1.2 m/s from the left), stands for 3 s, then walks on
    Scenario s;
    s.name = "person";
    s.person = {{0.8, 3.5, 2.0}, {2.47, 3.5, 0.0}, {5.5, 3.5, 0.0}, {7.6, 3.5, -2.5}};
    s.duration = 12.0;
    both(s, E::PASS, E::PASS, 8.0, 0.0, 6.0);
  }
  return out;
}

Result run(const Scenario& sc, const PlannerParams& params, double control_period, double lidar_rate) {
  PlannerParams p = params;
  p.control_period = control_period;
  Planner planner(p);
  const Limits& L = p.limits;
  Result res;
  res.name = sc.name;
  double x = sc.start_x, y = sc.start_y, yaw = sc.start_yaw, v = sc.start_v, w = 0;
  const int sub = 10;
  const double h = control_period / sub;
  const double lidar_period = 1.0 / lidar_rate;
  double next_scan = 0, t = 0;
  bool in_contact = false;
  double prev_fixed_clear = 1e9;
  std::mt19937 rng(static_cast<unsigned>(std::hash<std::string>()(sc.name)));
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  std::vector<double> cycle_ms;
  double sampled = 0;
  const int cycles = static_cast<int>(std::round(sc.duration / control_period));
  for (int c = 0; c < cycles; ++c, t = c * control_period) {
    if (t + 1e-9 >= next_scan) {  // a scan taken now, at the robot's current position
      std::vector<Point2> pts = sample_points(sc, t, x, y, 10.0);
      if (sc.noise > 0 || sc.dropout > 0) {
        std::vector<Point2> noisy;
        noisy.reserve(pts.size());
        for (const auto& q : pts) {
          if (sc.dropout > 0 && uni(rng) < sc.dropout) continue;
          noisy.push_back({q.x + sc.noise * gauss(rng), q.y + sc.noise * gauss(rng)});
        }
        pts.swap(noisy);
      }
      planner.setObstacles(pts, t);
      double px, py;
      if (sc.person_detected && person_at(sc, t, &px, &py)) planner.setPeople({{px, py}}, t);
      next_scan += lidar_period;
    }
    const RobotState s = RobotState::at(x, y, yaw, v, w, t);
    Request r = sc.kind == Request::VELOCITY ? Request::velocity(sc.req_v, sc.req_omega, t)
                                             : Request::goal(sc.goal_x, sc.goal_y, t);
    const PlanOutput o = planner.plan(s, r, t);
    static const char* trace = std::getenv("HF_LP_TRACE");
    if (trace && sc.name == trace)
      std::fprintf(stderr, "t=%.2f pose=(%.2f,%.2f,%.2f) v=%.2f w=%.2f -> cmd=(%.3f,%.3f) nom=(%.2f,%.2f) adm=%u/%u clear=%.2f %s\n", t, x,
                   y, yaw, v, w, o.v, o.omega, o.status.nominal_v, o.status.nominal_omega, o.status.admissible_count,
                   o.status.sampled, o.status.min_clearance, o.status.reason.c_str());
    cycle_ms.push_back(o.status.cycle_ms);
    sampled += o.status.sampled;
    res.interventions = o.status.interventions;
    if (o.status.emergency_stop) ++res.estops;
    // limits
    double sr = std::max(o.v > 0 ? o.v / L.max_v : (o.v < 0 ? o.v / L.min_v : 0.0), std::fabs(o.omega) / L.max_omega);
    res.max_speed_ratio = std::max(res.max_speed_ratio, sr);
    const bool braking = std::fabs(o.v) < std::fabs(v) || o.v * v < 0;
    const double a_lim = braking ? L.max_dec : L.max_acc;
    res.max_accel_ratio = std::max(res.max_accel_ratio, std::fabs(o.v - v) / (a_lim * control_period));
    res.max_accel_ratio = std::max(res.max_accel_ratio, std::fabs(o.omega - w) / (L.max_alpha * control_period));
    // base: follows the command at the limits (the command itself may be anything)
    for (int i = 0; i < sub; ++i) {
      const double tt = t + (i + 1) * h;
      const bool brk = std::fabs(o.v) < std::fabs(v) || o.v * v < 0;
      const double v1 = toward(v, o.v, (brk ? L.max_dec : L.max_acc) * h);
      const double w1 = toward(w, o.omega, L.max_alpha * h);
      const double vm = 0.5 * (v + v1), wm = 0.5 * (w + w1);
      const double dth = wm * h;
      const double chord = std::fabs(dth) > 1e-12 ? 2.0 * vm / wm * std::sin(0.5 * dth) : vm * h;
      x += chord * std::cos(yaw + 0.5 * dth);
      y += chord * std::sin(yaw + 0.5 * dth);
      yaw += dth;
      v = v1;
      w = w1;
      const double clear = obstacle_distance(sc, tt, x, y) - p.footprint_radius;
      res.min_clearance = std::min(res.min_clearance, clear);
      double fixed = 1e9, px, py;
      for (const auto& sg : sc.walls) fixed = std::min(fixed, seg_dist(sg, x, y));
      for (const auto& c : sc.pillars) fixed = std::min(fixed, std::hypot(x - c.x, y - c.y) - c.r);
      const double fixed_clear = fixed - p.footprint_radius;
      if (i + c > 0 && (fixed_clear - prev_fixed_clear) / h < -0.05)
        res.min_margin_excess = std::min(res.min_margin_excess, fixed_clear - p.marginAt(std::fabs(v)));
      prev_fixed_clear = fixed_clear;
      if (person_at(sc, tt, &px, &py))
        res.min_person_clearance =
            std::min(res.min_person_clearance, std::hypot(x - px, y - py) - sc.person_radius - p.footprint_radius);
      if (clear < 0 && !in_contact) ++res.collisions;
      in_contact = clear < 0;
    }
    if (sc.expect == Scenario::PASS && x >= sc.pass_x && !res.passed) {
      res.passed = true;
      res.y_at_pass = y;
      res.pass_time = t + control_period;
    }
  }
  res.cycles = cycles;
  res.final_x = x;
  res.final_y = y;
  res.final_v = v;
  res.stopped = std::fabs(v) < 0.05;
  res.success = res.collisions == 0 && (sc.expect != Scenario::PASS || res.passed) &&
                (sc.expect != Scenario::STOP || res.stopped);
  std::sort(cycle_ms.begin(), cycle_ms.end());
  res.median_cycle_ms = cycle_ms.empty() ? 0 : cycle_ms[cycle_ms.size() / 2];
  res.mean_sampled = cycles ? sampled / cycles : 0;
  return res;
}

}  // namespace sim
}  // namespace hf_local_planner
