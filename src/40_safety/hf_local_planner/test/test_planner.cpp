// Unit tests of the ROS-free planner core: parameters, distance transform, dynamic window,
// admissibility and braking feasibility, emergency stop, staleness, bad inputs, ablation.
#include <gtest/gtest.h>

#include <memory>

#include <cmath>
#include <random>
#include <string>

#include "hf_local_planner/distance_grid.h"
#include "hf_local_planner/params.h"
#include "hf_local_planner/planner.h"

using namespace hf_local_planner;

namespace {

std::vector<Point2> wall_x(double x, double y0, double y1, double spacing = 0.05) {
  std::vector<Point2> p;
  for (double y = y0; y <= y1 + 1e-9; y += spacing) p.push_back({x, y});
  return p;
}

RobotState state(double x, double y, double yaw, double v, double w, double stamp) {
  return RobotState::at(x, y, yaw, v, w, stamp);
}

}  // namespace

// ---------------------------------------------------------------- parameters
TEST(Params, DefaultsAreValidAndMatchRobotYaml) {
  PlannerParams p = parseParams({});
  EXPECT_DOUBLE_EQ(p.limits.max_v, 1.6);
  EXPECT_DOUBLE_EQ(p.limits.min_v, -0.3);
  EXPECT_DOUBLE_EQ(p.limits.max_omega, 2.0);
  EXPECT_DOUBLE_EQ(p.limits.max_acc, 1.2);
  EXPECT_DOUBLE_EQ(p.limits.max_dec, 2.0);
  EXPECT_DOUBLE_EQ(p.limits.max_alpha, 3.0);
  EXPECT_DOUBLE_EQ(p.footprint_radius, 0.30);
  EXPECT_EQ(p.mode, PlannerMode::SAFER);
}

TEST(Params, UnknownKeyNamesClosest) {
  try {
    parseParams({{"safety_margn", 0.3}});
    FAIL() << "no error";
  } catch (const ParamError& e) {
    EXPECT_NE(std::string(e.what()).find("safety_margin"), std::string::npos) << e.what();
  }
}

TEST(Params, TypeAndRangeErrors) {
  EXPECT_THROW(parseParams({{"max_v", std::string("fast")}}), ParamError);
  EXPECT_THROW(parseParams({{"max_v", -1.0}}), ParamError);
  EXPECT_THROW(parseParams({{"max_v", NAN}}), ParamError);
  EXPECT_THROW(parseParams({{"samples_v", 2.5}}), ParamError);
  EXPECT_THROW(parseParams({{"mode", std::string("yolo")}}), ParamError);
  EXPECT_THROW(parseParams({{"emergency_stop", 1}}), ParamError);
  EXPECT_THROW(parseParams({{"stop_distance", 0.3}}), ParamError);  // must be < safety_margin
  EXPECT_NO_THROW(parseParams({{"max_v", 1}}));                      // int accepted for double
  EXPECT_EQ(parseParams({{"mode", std::string("passthrough")}}).mode, PlannerMode::PASSTHROUGH);
}

// ---------------------------------------------------------------- distance transform
TEST(DistanceGrid, ConservativeAndTight) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  std::vector<Point2> pts;
  for (int i = 0; i < 400; ++i) pts.push_back({u(rng), u(rng)});
  DistanceGrid g;
  const double res = 0.05;
  g.build(0.2, -0.1, 3.5, res, pts);
  for (int i = 0; i < 3000; ++i) {
    const double x = u(rng), y = u(rng);
    const double exact = DistanceGrid::exactDistance(x, y, pts);
    const double d = g.distance(x, y);
    ASSERT_LE(d, exact + 1e-9) << "over-estimate at " << x << "," << y;
    ASSERT_GE(d, exact - 2.0 * res * std::sqrt(2.0) - 1e-6) << "too loose at " << x << "," << y;
    const double s = g.segmentDistance(x, y, x, y, 10.0);
    if (std::fabs(x) < 2.5 && std::fabs(y) < 2.5 && exact < 0.7)  // away from the grid border (a bound there)
      ASSERT_NEAR(s, exact, 1e-9);
    else
      ASSERT_LE(s, exact + 1e-9);
  }
}

TEST(DistanceGrid, SegmentDistanceExact) {
  std::vector<Point2> pts = {{1.0, 0.5}, {2.0, -0.3}, {0.0, 2.0}};
  DistanceGrid g;
  g.build(0, 0, 3.0, 0.05, pts);
  EXPECT_NEAR(g.segmentDistance(0, 0, 2, 0, 5.0), 0.3, 1e-9);
  EXPECT_NEAR(g.segmentDistance(0, 0, 0.5, 0, 5.0), std::hypot(0.5, 0.5), 1e-9);
  EXPECT_NEAR(g.segmentDistance(0, 0, 0.5, 0, 0.2), 0.2, 1e-12);  // limited
}

TEST(DistanceGrid, EmptyAndOutside) {
  DistanceGrid g;
  g.build(0, 0, 2.0, 0.05, {});
  EXPECT_GT(g.distance(0, 0), 1.9);
  // an obstacle outside the grid is still accounted for by the border bound
  std::vector<Point2> far = {{5.0, 0.0}};
  g.build(0, 0, 2.0, 0.05, far);
  EXPECT_LE(g.distance(1.5, 0), DistanceGrid::exactDistance(1.5, 0, far));
}

// ---------------------------------------------------------------- dynamic window
TEST(Window, ReachableInOnePeriod) {
  Planner pl;
  auto w = pl.dynamicWindow(1.0, 0.0);
  EXPECT_NEAR(w.v_hi, 1.0 + 1.2 * 0.05, 1e-12);
  EXPECT_NEAR(w.v_lo, 1.0 - 2.0 * 0.05, 1e-12);
  EXPECT_NEAR(w.w_hi, 3.0 * 0.05, 1e-12);
  EXPECT_NEAR(w.w_lo, -3.0 * 0.05, 1e-12);
  w = pl.dynamicWindow(1.59, 1.95);  // clipped by the velocity limits
  EXPECT_NEAR(w.v_hi, 1.6, 1e-12);
  EXPECT_NEAR(w.w_hi, 2.0, 1e-12);
  w = pl.dynamicWindow(0.05, 0.0);  // brake through zero, then reverse at max_acc
  EXPECT_NEAR(w.v_lo, -1.2 * (0.05 - 0.05 / 2.0), 1e-12);
  w = pl.dynamicWindow(3.0, 0.0);  // measured above the limit: the limit wins
  EXPECT_LE(w.v_hi, 1.6);
}

// ---------------------------------------------------------------- admissibility / braking
TEST(Admissibility, BrakingFeasibility) {
  Planner pl;
  const double R = pl.params().inflatedRadius();
  // wall 2 m ahead: full speed is still admissible
  pl.setObstacles(wall_x(2.0, -2, 2), 0.0);
  pl.prepareGrid(0, 0);
  RobotState s = state(0, 0, 0, 1.0, 0, 0);
  auto e = pl.evaluate(s, 1.0, 0.0, nullptr);
  EXPECT_TRUE(e.admissible);
  EXPECT_NEAR(e.stop_arc, 0.05 + 0.25, 0.01);  // ramp (1 m/s * 0.05 s) + v^2 / (2 * 2.0)
  EXPECT_NEAR(e.contact_arc, 2.0 - R - 0.01, 0.06);
  // wall so close that braking from 1 m/s cannot stop outside the margin
  pl.setObstacles(wall_x(R + 0.2, -2, 2), 0.0);
  pl.prepareGrid(0, 0);
  e = pl.evaluate(s, 1.0, 0.0, nullptr);
  EXPECT_FALSE(e.admissible);
  e = pl.evaluate(s, 0.9, 0.0, nullptr);  // even the hardest braking in one period
  EXPECT_FALSE(e.admissible);
  // standing still: rotating in place is always admissible with a circular footprint
  RobotState st = state(0, 0, 0, 0, 0, 0);
  e = pl.evaluate(st, 0.0, 0.15, nullptr);
  EXPECT_TRUE(e.admissible);
}

// A very slow rollout is extended past the horizon to its stopping point (safety check), but what the
// score sees stays within the horizon: time to contact at most the horizon, progress only as far as the
// robot gets in `horizon` s. Otherwise creeping at 2 mm/s toward a wall outscores every real command.
TEST(Admissibility, SlowRolloutsScoredWithinTheHorizon) {
  Planner pl;
  const double R = pl.params().inflatedRadius();
  pl.setObstacles(wall_x(R + 0.05, -2, 2), 0.0);
  pl.prepareGrid(0, 0);
  Request goal = Request::goal(3.0, 0.0, 0.0);
  RobotState s = state(0, 0, 0, 0.002, 0, 0);
  auto e = pl.evaluate(s, 0.002, 0.0, &goal);
  EXPECT_TRUE(e.admissible);
  EXPECT_LE(e.time_to_contact, pl.params().horizon + 1e-9);
  EXPECT_NEAR(e.horizon_x, 0.002 * pl.params().horizon, 1e-4);
  EXPECT_NEAR(e.min_goal_dist, 3.0 - 0.002 * pl.params().horizon, 1e-3);
  EXPECT_GT(e.end_x, e.horizon_x);  // the safety check did look further
}

TEST(Admissibility, BrakingArcCurvaturePreserved) {
  Planner pl;
  EXPECT_NEAR(pl.brakingArc(1.0, 0.0), 0.25, 1e-12);
  // omega dominates: t_b = 2.0 / 3.0
  EXPECT_NEAR(pl.brakingArc(0.5, 2.0), 0.5 * 0.5 * (2.0 / 3.0), 1e-12);
  EXPECT_NEAR(pl.brakingArc(-0.3, 0.0), 0.5 * 0.3 * 0.15, 1e-12);
}

// Property: every command the planner outputs leaves a braking manoeuvre (one period of ramp, then
// braking at the limits on the same arc) that stays outside the margin, checked against the exact
// point distances in random cluttered scenes.
TEST(Admissibility, ChosenCommandsAreBrakingFeasible) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  PlannerParams p;
  Planner pl(p);
  const double R = p.inflatedRadius();
  int checked = 0;
  for (int trial = 0; trial < 150; ++trial) {
    std::vector<Point2> pts;
    for (int k = 0; k < 6; ++k) {  // random pillars (as rings of points)
      const double cx = 0.8 + 3.0 * u(rng), cy = -1.5 + 3.0 * u(rng), r = 0.1 + 0.3 * u(rng);
      for (int i = 0; i < 40; ++i) pts.push_back({cx + r * std::cos(i * 0.157), cy + r * std::sin(i * 0.157)});
    }
    pl.setObstacles(pts, 0.0);
    RobotState s = state(0, 0, -0.5 + u(rng), 1.5 * u(rng), -1.0 + 2.0 * u(rng), 0.0);
    if (DistanceGrid::exactDistance(0, 0, pts) < R + 0.05) continue;
    const Request r = (trial % 2) ? Request::velocity(1.6, -0.5 + u(rng), 0.0) : Request::goal(5.0, 0.0, 0.0);
    const PlanOutput o = pl.plan(s, r, 0.0);
    if (!o.status.admissible) continue;
    ++checked;
    // integrate: linear ramp over one period, then curvature-preserving braking at the limits
    double x = 0, y = 0, th = s.yaw, t = 0;
    const double dt = 0.001;
    for (; t < p.control_period; t += dt) {
      const double f = (t + 0.5 * dt) / p.control_period;
      const double v = s.v + (o.v - s.v) * f, w = s.omega + (o.omega - s.omega) * f;
      x += v * dt * std::cos(th + 0.5 * w * dt);
      y += v * dt * std::sin(th + 0.5 * w * dt);
      th += w * dt;
      ASSERT_GE(DistanceGrid::exactDistance(x, y, pts), R - 1e-3) << "trial " << trial;
    }
    const double tb = std::max(std::fabs(o.v) / p.limits.max_dec, std::fabs(o.omega) / p.limits.max_alpha);
    for (double tt = 0; tt < tb; tt += dt) {
      const double f = 1.0 - (tt + 0.5 * dt) / tb;
      const double v = o.v * f, w = o.omega * f;
      x += v * dt * std::cos(th + 0.5 * w * dt);
      y += v * dt * std::sin(th + 0.5 * w * dt);
      th += w * dt;
      ASSERT_GE(DistanceGrid::exactDistance(x, y, pts), R - 1e-3) << "trial " << trial << " braking";
    }
  }
  EXPECT_GT(checked, 50);
}

TEST(Admissibility, NothingAdmissibleBrakesAtTheLimit) {
  Planner pl;
  const double R = pl.params().inflatedRadius();
  // braking from 1.1 m/s needs ~0.36 m beyond the margin; the braking-aware e-stop reaches 0.82 m
  pl.setObstacles(wall_x(0.87, -2, 2), 0.0);
  (void)R;
  const PlanOutput o = pl.plan(state(0, 0, 0, 1.2, 0.5, 0.0), Request::velocity(1.2, 0.5, 0.0), 0.0);
  EXPECT_FALSE(o.status.admissible);
  EXPECT_TRUE(o.status.intervened);
  EXPECT_FALSE(o.status.emergency_stop);
  EXPECT_NEAR(o.v, 1.2 - 2.0 * 0.05, 1e-9);
  EXPECT_NEAR(o.omega, 0.5 - 3.0 * 0.05, 1e-9);
  EXPECT_NE(o.status.reason.find("no admissible"), std::string::npos);
}

TEST(Admissibility, RotatesInPlaceWhenStoppedAndBlocked) {
  Planner pl;
  const double R = pl.params().inflatedRadius();
  pl.setObstacles(wall_x(R - 0.05, -2, 2), 0.0);  // already inside the margin, standing
  const PlanOutput o = pl.plan(state(0, 0, 0, 0, 0, 0.0), Request::velocity(0.5, 1.0, 0.0), 0.0);
  // never toward the wall; backing away (recovery: the clearance grows) is allowed
  EXPECT_LE(o.v, 1e-9);
  EXPECT_GE(o.v, -0.3 * 0.05 * 4 - 1e-9);
  EXPECT_GT(o.omega, 0.1);  // turning toward the request within the window (<= 0.15)
  EXPECT_LE(o.omega, 3.0 * 0.05 + 1e-9);
}

TEST(Admissibility, FreeSpaceFollowsTheRequest) {
  Planner pl;
  pl.setObstacles({}, 0.0);
  const PlanOutput o = pl.plan(state(0, 0, 0, 1.0, 0.1, 0.0), Request::velocity(1.0, 0.1, 0.0), 0.0);
  EXPECT_NEAR(o.v, 1.0, 1e-9);
  EXPECT_NEAR(o.omega, 0.1, 1e-9);
  EXPECT_FALSE(o.status.intervened);
  EXPECT_GE(o.status.sampled, 500u);
  EXPECT_TRUE(o.status.reason.empty()) << o.status.reason;
}

TEST(Admissibility, InterventionsCounted) {
  Planner pl;
  const double R = pl.params().inflatedRadius();
  pl.setObstacles(wall_x(R + 0.3, -2, 2), 0.0);
  for (int i = 0; i < 5; ++i) pl.plan(state(0, 0, 0, 1.0, 0, 0.0), Request::velocity(1.0, 0.0, 0.0), 0.0);
  EXPECT_EQ(pl.interventions(), 5u);
  pl.setObstacles({}, 0.0);
  pl.plan(state(0, 0, 0, 1.0, 0, 0.0), Request::velocity(1.0, 0.0, 0.0), 0.0);
  EXPECT_EQ(pl.interventions(), 5u);
}

TEST(Obstacles, RepeatedAndNewScans) {
  Planner pl;
  const RobotState s = state(0, 0, 0, 1.0, 0, 0.0);
  pl.setObstacles(wall_x(0.8, -2, 2), 0.0);
  const PlanOutput a = pl.plan(s, Request::velocity(1.0, 0.0, 0.0), 0.0);
  pl.setObstacles(wall_x(0.8, -2, 2), 0.05);  // the same scan again, newer stamp
  const PlanOutput b = pl.plan(state(0, 0, 0, 1.0, 0, 0.05), Request::velocity(1.0, 0.0, 0.05), 0.05);
  EXPECT_DOUBLE_EQ(a.v, b.v);
  EXPECT_FALSE(b.status.emergency_stop);  // the stamp was refreshed
  pl.setObstacles({}, 0.1);                // a new scan: free space
  const PlanOutput c = pl.plan(state(0, 0, 0, 1.0, 0, 0.1), Request::velocity(1.0, 0.0, 0.1), 0.1);
  EXPECT_NEAR(c.v, 1.0, 1e-9);
  EXPECT_LT(a.v, 1.0);
}

// ---------------------------------------------------------------- goal mode
TEST(Goal, DrivesTowardAndStopsAtGoal) {
  Planner pl;
  pl.setObstacles({}, 0.0);
  PlanOutput o = pl.plan(state(0, 0, 0, 0.5, 0, 0.0), Request::goal(3.0, 0.0, 0.0), 0.0);
  EXPECT_GT(o.v, 0.5);
  EXPECT_EQ(o.status.mode, MODE_GOAL);
  o = pl.plan(state(3.0, 0.02, 0, 0.05, 0, 0.0), Request::goal(3.0, 0.0, 0.0), 0.0);
  EXPECT_NEAR(o.v, 0.0, 1e-9);  // within goal_tolerance: brake
  // goal behind: turn first
  o = pl.plan(state(0, 0, 0, 0.0, 0, 0.0), Request::goal(-3.0, 0.1, 0.0), 0.0);
  EXPECT_NEAR(o.v, 0.0, 0.02);
  EXPECT_GT(std::fabs(o.omega), 0.1);
}

// ---------------------------------------------------------------- emergency stop
TEST(EStop, ObstacleAheadZeroesCommand) {
  Planner pl;
  pl.setObstacles({{0.3 + 0.05, 0.0}}, 0.0);
  const PlanOutput o = pl.plan(state(0, 0, 0, 0.5, 0, 0.0), Request::velocity(0.5, 0.0, 0.0), 0.0);
  EXPECT_TRUE(o.status.emergency_stop);
  EXPECT_TRUE(o.status.intervened);
  EXPECT_EQ(o.v, 0.0);
  EXPECT_EQ(o.omega, 0.0);
  EXPECT_NE(o.status.reason.find("emergency stop"), std::string::npos);
}

TEST(EStop, NotBehindNorWhileRotating) {
  PlannerParams p;
  p.mode = PlannerMode::PASSTHROUGH;  // the e-stop alone (the planner would also act)
  Planner pl(p);
  pl.setObstacles({{-0.35, 0.0}}, 0.0);  // behind while driving forward
  PlanOutput o = pl.plan(state(0, 0, 0, 0.5, 0, 0.0), Request::velocity(0.5, 0.0, 0.0), 0.0);
  EXPECT_FALSE(o.status.emergency_stop);
  EXPECT_GT(o.v, 0.4);
  pl.setObstacles({{0.35, 0.0}}, 0.0);  // in front while rotating in place
  o = pl.plan(state(0, 0, 0, 0.0, 0.5, 0.0), Request::velocity(0.0, 0.5, 0.0), 0.0);
  EXPECT_FALSE(o.status.emergency_stop);
  EXPECT_GT(o.omega, 0.4);
  pl.setObstacles({{-0.35, 0.0}}, 0.0);  // behind while reversing
  o = pl.plan(state(0, 0, 0, -0.2, 0, 0.0), Request::velocity(-0.2, 0.0, 0.0), 0.0);
  EXPECT_TRUE(o.status.emergency_stop);
}

TEST(EStop, BrakingAwareCorridor) {
  PlannerParams p;
  p.mode = PlannerMode::PASSTHROUGH;
  Planner pl(p);
  // 0.4 m ahead of the footprint at 1.2 m/s: braking needs 0.36 m + 0.06 m of travel
  pl.setObstacles({{0.3 + 0.4, 0.0}}, 0.0);
  PlanOutput o = pl.plan(state(0, 0, 0, 1.2, 0, 0.0), Request::velocity(1.2, 0.0, 0.0), 0.0);
  EXPECT_TRUE(o.status.emergency_stop);
  p.estop_braking = false;
  Planner plain(p);
  plain.setObstacles({{0.3 + 0.4, 0.0}}, 0.0);
  o = plain.plan(state(0, 0, 0, 1.2, 0, 0.0), Request::velocity(1.2, 0.0, 0.0), 0.0);
  EXPECT_FALSE(o.status.emergency_stop);
}

TEST(EStop, CorridorFollowsTheArcOfTheCommand) {
  PlannerParams p;
  p.safety_margin = 0.11;  // the planner itself lets the robot pass 0.15 m from the point
  // 1.2 m/s turning left on a 1 m radius: braking corridor 0.82 m along the arc
  Planner pl(p);
  pl.setObstacles({{0.8, -0.15}}, 0.0);  // ahead and right: in the straight corridor, 0.4 m off the arc
  PlanOutput o = pl.plan(state(0, 0, 0, 1.2, 1.2, 0.0), Request::velocity(1.2, 1.2, 0.0), 0.0);
  EXPECT_FALSE(o.status.emergency_stop) << o.status.reason;
  o = pl.plan(state(0, 0, 0, 1.2, 0.0, 0.0), Request::velocity(1.2, 0.0, 0.0), 0.0);  // driving straight at it
  EXPECT_TRUE(o.status.emergency_stop);
  // 1.0 m/s on a 0.5 m radius: a point on the arc 0.61 m along it (70 deg), outside the straight corridor
  const double a = 70.0 * M_PI / 180.0;
  pl.setObstacles({{0.5 * std::sin(a), 0.5 * (1 - std::cos(a))}}, 0.0);
  o = pl.plan(state(0, 0, 0, 1.0, 2.0, 0.0), Request::velocity(1.0, 2.0, 0.0), 0.0);
  EXPECT_TRUE(o.status.emergency_stop) << o.status.reason;
  o = pl.plan(state(0, 0, 0, 1.0, -2.0, 0.0), Request::velocity(1.0, -2.0, 0.0), 0.0);  // turning away from it
  EXPECT_FALSE(o.status.emergency_stop) << o.status.reason;
  // without the planner (passthrough) the straight corridor counts as well
  p.mode = PlannerMode::PASSTHROUGH;
  Planner bare(p);
  bare.setObstacles({{0.8, -0.15}}, 0.0);
  o = bare.plan(state(0, 0, 0, 1.2, 1.2, 0.0), Request::velocity(1.2, 1.2, 0.0), 0.0);
  EXPECT_TRUE(o.status.emergency_stop) << o.status.reason;
}

TEST(EStop, CanBeDisabledForAblation) {
  PlannerParams p;
  p.mode = PlannerMode::PASSTHROUGH;
  p.emergency_stop = false;
  Planner pl(p);
  pl.setObstacles({{0.35, 0.0}}, 0.0);
  const PlanOutput o = pl.plan(state(0, 0, 0, 0.5, 0, 0.0), Request::velocity(0.5, 0.0, 0.0), 0.0);
  EXPECT_FALSE(o.status.emergency_stop);
  EXPECT_NEAR(o.v, 0.5, 1e-9);
}

// ---------------------------------------------------------------- staleness
TEST(Staleness, ObstaclesOdomAndRequest) {
  Planner pl;
  const Request req = Request::velocity(1.0, 0.0, 10.0);
  // never received obstacles
  PlanOutput o = pl.plan(state(0, 0, 0, 1.0, 0, 10.0), req, 10.0);
  EXPECT_TRUE(o.status.emergency_stop);
  EXPECT_EQ(o.v, 0.0);
  EXPECT_NE(o.status.reason.find("no obstacle data"), std::string::npos) << o.status.reason;
  // stale obstacles
  pl.setObstacles({}, 9.0);
  o = pl.plan(state(0, 0, 0, 1.0, 0, 10.0), req, 10.0);
  EXPECT_TRUE(o.status.emergency_stop);
  EXPECT_NE(o.status.reason.find("obstacle data stale"), std::string::npos) << o.status.reason;
  // fresh obstacles, stale odometry
  pl.setObstacles({}, 10.0);
  o = pl.plan(state(0, 0, 0, 1.0, 0, 9.5), req, 10.0);
  EXPECT_TRUE(o.status.emergency_stop);
  EXPECT_NE(o.status.reason.find("odometry stale"), std::string::npos) << o.status.reason;
  // all fresh
  o = pl.plan(state(0, 0, 0, 1.0, 0, 10.0), req, 10.0);
  EXPECT_FALSE(o.status.emergency_stop);
  EXPECT_NEAR(o.v, 1.0, 1e-9);
  // stale request: brake to a stop at the deceleration limit (not an e-stop)
  o = pl.plan(state(0, 0, 0, 1.0, 0, 11.0), Request::velocity(1.0, 0.0, 10.0), 11.0);
  pl.setObstacles({}, 11.0);
  o = pl.plan(state(0, 0, 0, 1.0, 0, 11.0), Request::velocity(1.0, 0.0, 10.0), 11.0);
  EXPECT_FALSE(o.status.emergency_stop);
  EXPECT_NEAR(o.v, 1.0 - 2.0 * 0.05, 1e-9);
  EXPECT_NE(o.status.reason.find("stale"), std::string::npos);
  // no request at all
  o = pl.plan(state(0, 0, 0, 0.05, 0, 11.0), Request(), 11.0);
  EXPECT_EQ(o.status.mode, MODE_IDLE);
  EXPECT_NEAR(o.v, 0.0, 1e-9);
}

TEST(Staleness, WithoutEStopBrakes) {
  PlannerParams p;
  p.emergency_stop = false;
  Planner pl(p);
  const PlanOutput o = pl.plan(state(0, 0, 0, 1.0, 0, 10.0), Request::velocity(1.0, 0.0, 10.0), 10.0);
  EXPECT_FALSE(o.status.emergency_stop);
  EXPECT_NEAR(o.v, 0.9, 1e-9);
}

// ---------------------------------------------------------------- bad inputs
TEST(BadInput, NanAndHugeRequests) {
  Planner pl;
  pl.setObstacles({}, 0.0);
  const RobotState s = state(0, 0, 0, 1.0, 0, 0.0);
  for (double bad : {double(NAN), double(INFINITY), -double(INFINITY), 1e9}) {
    PlanOutput o = pl.plan(s, Request::velocity(bad, 0.0, 0.0), 0.0);
    EXPECT_NEAR(o.v, 0.9, 1e-9) << bad;  // braking
    EXPECT_NE(o.status.reason.find("rejected"), std::string::npos) << o.status.reason;
    o = pl.plan(s, Request::velocity(0.5, bad, 0.0), 0.0);
    EXPECT_NEAR(o.v, 0.9, 1e-9);
  }
  // above the limits but finite: clamped (never above the limits)
  PlanOutput o = pl.plan(state(0, 0, 0, 1.6, 2.0, 0.0), Request::velocity(50.0, 50.0, 0.0), 0.0);
  EXPECT_LE(o.v, 1.6);
  EXPECT_LE(o.omega, 2.0);
  o = pl.plan(state(0, 0, 0, -0.3, 0, 0.0), Request::velocity(-50.0, 0.0, 0.0), 0.0);
  EXPECT_GE(o.v, -0.3);
}

TEST(BadInput, NanGoalOdometryAndPoints) {
  Planner pl;
  pl.setObstacles({{NAN, 1.0}, {2.0, INFINITY}, {3.0, 0.0}}, 0.0);
  EXPECT_EQ(pl.droppedPoints(), 2u);
  EXPECT_EQ(pl.obstacleCount(), 1u);
  PlanOutput o = pl.plan(state(0, 0, 0, 1.0, 0, 0.0), Request::goal(NAN, 0.0, 0.0), 0.0);
  EXPECT_NEAR(o.v, 0.9, 1e-9);
  EXPECT_NE(o.status.reason.find("rejected goal"), std::string::npos);
  o = pl.plan(state(0, 0, 0, 1.0, 0, 0.0), Request::goal(1e12, 0.0, 0.0), 0.0);
  EXPECT_NE(o.status.reason.find("rejected goal"), std::string::npos);
  o = pl.plan(state(0, 0, 0, 1.0, 0, 0.0), Request::goal(1.0, 0.0, 0.0, INFINITY), 0.0);
  EXPECT_NE(o.status.reason.find("rejected goal"), std::string::npos);
  o = pl.plan(state(NAN, 0, 0, 1.0, 0, 0.0), Request::velocity(1.0, 0.0, 0.0), 0.0);
  EXPECT_TRUE(o.status.emergency_stop);
  EXPECT_EQ(o.v, 0.0);
  o = pl.plan(state(0, 0, 0, NAN, 0, 0.0), Request::velocity(1.0, 0.0, 0.0), 0.0);
  EXPECT_TRUE(o.status.emergency_stop);
  o = pl.plan(state(0, 0, 0, 1.0, 0, 0.0), Request::velocity(1.0, 0.0, 0.0), NAN);
  EXPECT_TRUE(o.status.emergency_stop);
}

// ---------------------------------------------------------------- ablation
TEST(Passthrough, ClampsToWindowWithoutPlanning) {
  PlannerParams p;
  p.mode = PlannerMode::PASSTHROUGH;
  Planner pl(p);
  pl.setObstacles(wall_x(1.5, -2, 2), 0.0);  // the safer planner would slow down here
  PlanOutput o = pl.plan(state(0, 0, 0, 1.0, 0, 0.0), Request::velocity(1.6, 1.0, 0.0), 0.0);
  EXPECT_EQ(o.status.mode, MODE_PASSTHROUGH);
  EXPECT_NEAR(o.v, 1.0 + 1.2 * 0.05, 1e-9);
  EXPECT_NEAR(o.omega, 3.0 * 0.05, 1e-9);
  EXPECT_FALSE(o.status.intervened);
  Planner safer;
  safer.setObstacles(wall_x(0.85, -2, 2), 0.0);
  o = safer.plan(state(0, 0, 0, 1.0, 0, 0.0), Request::velocity(1.6, 0.0, 0.0), 0.0);
  EXPECT_LT(o.v, 1.0);
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}

// ---------------------------------------------------------------- walking people in the rollouts
namespace {

std::vector<Point2> person_points(double cx, double cy, double r = 0.2) {
  std::vector<Point2> p;
  for (int k = 0; k < 24; ++k) p.push_back({cx + r * std::cos(k * M_PI / 12), cy + r * std::sin(k * M_PI / 12)});
  return p;
}

// The robot drives +x at `v` for 1 s at 20 Hz with a person walking at `vp` along +x who is `gap` m ahead
// (centre to centre) at the end; returns the last cycle's output for a request of `request_v`.
PlanOutput follow_walker(double decel, double v, double gap, double vp, double request_v,
                         std::unique_ptr<Planner>* out_planner = nullptr,
                         bool approaching_only = false) {
  PlannerParams p;
  p.people_predict_decel = decel;
  p.people_predict_approaching_only = approaching_only;
  auto pl = std::make_unique<Planner>(p);
  PlanOutput o;
  for (int i = 0; i <= 20; ++i) {
    const double t = 0.05 * i, rx = v * t, px = rx + gap + (vp - v) * (t - 1.0);
    pl->setObstacles(person_points(px, 0.0), t);
    pl->setPeople({{px, 0.0}}, t);
    o = pl->plan(state(rx, 0, 0, v, 0, t), Request::velocity(request_v, 0.0, t), t);
  }
  if (out_planner) *out_planner = std::move(pl);
  return o;
}

}  // namespace

TEST(PeopleMotion, ParametersValidated) {
  EXPECT_NO_THROW(parseParams({{"people_predict_decel", 2.5}}));
  EXPECT_THROW(parseParams({{"people_predict_decel", 0.2}}), ParamError);  // 0 = off, else a real deceleration
  EXPECT_THROW(parseParams({{"people_motion_radius", 2.0}}), ParamError);
  EXPECT_THROW(parseParams({{"people_velocty_window", 0.5}}), ParamError);
}

TEST(PeopleMotion, TracksTheVelocityOfAWalkingPersonSeenByTwoCameras) {
  PlannerParams p;
  p.people_predict_decel = 2.5;
  Planner pl(p);
  for (int i = 0; i <= 15; ++i) {
    const double t = i / 15.0, x = 2.0 + 1.2 * t, y = 1.0 - 0.4 * t;
    // the same person from two cameras, 5 cm apart, and a bystander standing still
    pl.setPeople({{x, y}, {x + 0.05, y}, {-1.0, 3.0}}, t);
    pl.setPeople({{x, y}, {x + 0.05, y}, {-1.0, 3.0}}, t);  // the same frame again changes nothing
  }
  ASSERT_EQ(pl.peopleTracks().size(), 2u);
  const auto& a = pl.peopleTracks()[0].x > 0 ? pl.peopleTracks()[0] : pl.peopleTracks()[1];
  const auto& b = pl.peopleTracks()[0].x > 0 ? pl.peopleTracks()[1] : pl.peopleTracks()[0];
  EXPECT_NEAR(a.vx, 1.2, 0.05);
  EXPECT_NEAR(a.vy, -0.4, 0.05);
  EXPECT_NEAR(std::hypot(b.vx, b.vy), 0.0, 1e-6);
  // one frame the detector misses the walker: the track keeps its history and is found again
  pl.setPeople({{-1.0, 3.0}}, 16.0 / 15.0);
  EXPECT_EQ(pl.peopleTracks().size(), 2u);
  pl.setPeople({{2.0 + 1.2 * 17.0 / 15.0, 1.0 - 0.4 * 17.0 / 15.0}, {-1.0, 3.0}}, 17.0 / 15.0);
  ASSERT_EQ(pl.peopleTracks().size(), 2u);
  for (const auto& t : pl.peopleTracks())
    if (t.x > 0) EXPECT_NEAR(t.vx, 1.2, 0.05);
  // a person gone for longer is dropped
  pl.setPeople({{-1.0, 3.0}}, 2.0);
  EXPECT_EQ(pl.peopleTracks().size(), 1u);
  pl.clearPeople();
  EXPECT_TRUE(pl.peopleTracks().empty());
}

TEST(PeopleMotion, FollowsAWalkingPersonCloserThanAStandingOne) {
  // 1.3 m/s behind a person 1.1 m ahead walking at 1.3 m/s: as a static obstacle the person's back is
  // 0.34 m beyond the inflated footprint, less than the 0.49 m the robot needs to stop, so the planner
  // brakes; predicted (braking at 2.5 m/s^2 at worst) the person frees 0.34 m more and 1.3 m/s is safe.
  std::unique_ptr<Planner> moving;
  const PlanOutput predicted = follow_walker(2.5, 1.3, 1.1, 1.3, 1.3, &moving);
  const PlanOutput as_static = follow_walker(0.0, 1.3, 1.1, 1.3, 1.3);
  ASSERT_EQ(moving->movingPeople().size(), 1u);
  EXPECT_NEAR(moving->movingPeople()[0].speed, 1.3, 0.05);
  EXPECT_NEAR(moving->movingPeople()[0].radius, 0.2, 0.01);
  EXPECT_NEAR(predicted.v, 1.3, 0.02) << predicted.status.reason;
  EXPECT_FALSE(predicted.status.emergency_stop);
  EXPECT_LT(as_static.v, 1.25) << as_static.status.reason;  // braking from 1.3 m/s
  // a person standing still (not predicted) is a static obstacle
  const PlanOutput standing = follow_walker(2.5, 1.3, 1.1, 0.0, 1.3);
  EXPECT_LT(standing.v, 1.25) << standing.status.reason;
}

TEST(PeopleMotion, APersonWalkingAtTheRobotSlowsItEarlier) {
  // a person 1.5 m ahead walking at the robot at 1.5 m/s: static, 1.2 m/s is admissible (0.74 m of room,
  // 0.42 m to stop); predicted, the person covers 0.45 m even if they stop now, and it is not
  const PlanOutput predicted = follow_walker(2.5, 1.2, 1.5, -1.5, 1.2);
  const PlanOutput as_static = follow_walker(0.0, 1.2, 1.5, -1.5, 1.2);
  EXPECT_NEAR(as_static.v, 1.2, 0.02) << as_static.status.reason;
  EXPECT_LT(predicted.v, as_static.v - 0.05) << predicted.status.reason;
}

TEST(PeopleMotion, TheEStopCreditsAWalkingPersonsBrakingDistance) {
  // 1.4 m/s with a person's back 0.88 m ahead of the centre: the braking corridor (0.96 m) holds them;
  // walking away at 1.4 m/s they need 0.39 m to stop, so the e-stop lets the robot follow
  const PlanOutput as_static = follow_walker(0.0, 1.4, 1.08, 1.4, 1.4);
  const PlanOutput predicted = follow_walker(2.5, 1.4, 1.08, 1.4, 1.4);
  EXPECT_TRUE(as_static.status.emergency_stop) << as_static.status.reason;
  EXPECT_FALSE(predicted.status.emergency_stop) << predicted.status.reason;
  EXPECT_GT(predicted.v, 1.3);
  // within stop_distance of the footprint nothing is credited
  const PlanOutput touching = follow_walker(2.5, 0.5, 0.3 + 0.2 + 0.05, 0.5, 0.5);
  EXPECT_TRUE(touching.status.emergency_stop) << touching.status.reason;
}

TEST(PeopleMotion, ApproachingOnlyPredictsThoseWalkingAtTheRobotAndCreditsNobody) {
  EXPECT_NO_THROW(parseParams({{"people_predict_approaching_only", true}}));
  // walking away (the followed target): a static obstacle, exactly as with prediction off
  std::unique_ptr<Planner> away;
  const PlanOutput a = follow_walker(2.5, 1.3, 1.1, 1.3, 1.3, &away, true);
  const PlanOutput as_static = follow_walker(0.0, 1.3, 1.1, 1.3, 1.3);
  EXPECT_TRUE(away->movingPeople().empty());
  EXPECT_DOUBLE_EQ(a.v, as_static.v);
  EXPECT_DOUBLE_EQ(a.omega, as_static.omega);
  const PlanOutput e_away = follow_walker(2.5, 1.4, 1.08, 1.4, 1.4, nullptr, true);
  EXPECT_TRUE(e_away.status.emergency_stop) << e_away.status.reason;  // no braking distance credited
  // walking at the robot: predicted, the robot slows earlier than for a static person
  std::unique_ptr<Planner> at;
  const PlanOutput b = follow_walker(2.5, 1.2, 1.5, -1.5, 1.2, &at, true);
  const PlanOutput b_static = follow_walker(0.0, 1.2, 1.5, -1.5, 1.2);
  EXPECT_EQ(at->movingPeople().size(), 1u);
  EXPECT_LT(b.v, b_static.v - 0.05) << b.status.reason;
}

TEST(PeopleMotion, AStopIsSeenWithinTheStopWindow) {
  EXPECT_NO_THROW(parseParams({{"people_stop_window", 0.2}}));
  EXPECT_THROW(parseParams({{"people_stop_window", 0.01}}), ParamError);                        // 0 or >= 0.05
  EXPECT_THROW(parseParams({{"people_stop_window", 0.6}, {"people_velocity_window", 0.5}}), ParamError);
  // walking +x at 1.4 m/s for 1 s at 15 Hz, then standing still: the track's speed 0.2 s after the stop
  auto speed_after_stop = [](double stop_window, double after) {
    PlannerParams p;
    p.people_predict_decel = 2.5;
    p.people_stop_window = stop_window;
    Planner pl(p);
    double speed = -1.0;
    for (int i = 0; i <= 30; ++i) {
      const double t = i / 15.0, x = 2.0 + 1.4 * std::min(t, 1.0);
      pl.setPeople({{x, 0.5}}, t);
      if (t <= 1.0 + after + 1e-9) speed = std::hypot(pl.peopleTracks()[0].vx, pl.peopleTracks()[0].vy);
    }
    return speed;
  };
  EXPECT_NEAR(speed_after_stop(0.2, 0.0), 1.4, 0.05);  // still walking: the whole speed is credited
  EXPECT_NEAR(speed_after_stop(0.0, 0.0), 1.4, 0.05);
  EXPECT_LT(speed_after_stop(0.2, 0.2), 0.05);         // stopped 3 frames ago: nothing credited
  EXPECT_GT(speed_after_stop(0.0, 0.2), 0.5);          // the 0.5 s line alone still says walking
  // slowing down: credited no more than the last frames show
  PlannerParams p;
  p.people_predict_decel = 2.5;
  p.people_stop_window = 0.2;
  Planner pl(p);
  for (int i = 0; i <= 15; ++i) {
    const double t = i / 15.0, x = t < 0.7 ? 1.4 * t : 1.4 * 0.7 + 0.5 * (t - 0.7);
    pl.setPeople({{x, 0.0}}, t);
  }
  EXPECT_NEAR(pl.peopleTracks()[0].vx, 0.5, 0.05);
}

TEST(PeopleMotion, StandingPeopleChangeNothing) {
  PlannerParams off, on;
  on.people_predict_decel = 2.5;
  Planner a(off), b(on);
  for (int i = 0; i <= 20; ++i) {
    const double t = 0.05 * i;
    for (Planner* pl : {&a, &b}) {
      pl->setObstacles(person_points(1.0, 0.1), t);
      pl->setPeople({{1.0 + 0.01 * std::sin(7.0 * i), 0.1}}, t);  // detection noise, no walking
    }
    const PlanOutput oa = a.plan(state(0, 0, 0, 0.6, 0, t), Request::velocity(0.8, 0.2, t), t);
    const PlanOutput ob = b.plan(state(0, 0, 0, 0.6, 0, t), Request::velocity(0.8, 0.2, t), t);
    EXPECT_DOUBLE_EQ(oa.v, ob.v);
    EXPECT_DOUBLE_EQ(oa.omega, ob.omega);
  }
  EXPECT_TRUE(b.movingPeople().empty());
}
