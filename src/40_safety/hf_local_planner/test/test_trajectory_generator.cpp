// gtest: TrajectoryGenerator (window, samples, braking) and RolloutStepper alone.
#include <gtest/gtest.h>

#include <cmath>

#include "hf_local_planner/trajectory_generator.h"

using namespace hf_local_planner;

namespace {
RobotState moving(double v, double omega) {
  RobotState s;
  s.v = v;
  s.omega = omega;
  return s;
}
// Steps through the whole rollout; returns the number of steps.
int rollOut(RolloutStepper* r) {
  RolloutStep st;
  int steps = 0;
  while (r->next(&st)) ++steps;
  return steps;
}
}  // namespace

TEST(TrajectoryGenerator, FocusBoxStaysInsideTheWindow) {
  PlannerParams p;
  TrajectoryGenerator gen(p);
  const Window W{0.0, 1.0, -1.0, 1.0};
  const Window b = gen.focusBox(W, 0.95, -0.9);  // near the corner: shifted, not shrunk
  EXPECT_NEAR(b.v_hi - b.v_lo, 0.5, 1e-12);
  EXPECT_NEAR(b.w_hi - b.w_lo, 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(b.v_hi, 1.0);
  EXPECT_DOUBLE_EQ(b.w_lo, -1.0);
}

TEST(TrajectoryGenerator, SampleBoxSpansTheBox) {
  PlannerParams p;
  p.samples_v = 3;
  p.samples_omega = 2;
  TrajectoryGenerator gen(p);
  std::vector<Command> c;
  gen.sampleBox({0.0, 1.0, -0.5, 0.5}, &c);
  ASSERT_EQ(c.size(), 6u);
  EXPECT_DOUBLE_EQ(c.front().v, 0.0);
  EXPECT_DOUBLE_EQ(c.front().omega, -0.5);
  EXPECT_DOUBLE_EQ(c[3].v, 0.5);
  EXPECT_DOUBLE_EQ(c.back().v, 1.0);
  EXPECT_DOUBLE_EQ(c.back().omega, 0.5);
}

TEST(TrajectoryGenerator, BrakeAtTheDecelerationLimitThenRotate) {
  PlannerParams p;
  TrajectoryGenerator gen(p);
  RobotState s;
  s.v = 1.0;
  s.omega = 0.5;
  Command b = gen.brake(s, 1.0, true);
  EXPECT_NEAR(b.v, 1.0 - p.limits.max_dec * p.control_period, 1e-12);
  EXPECT_NEAR(b.omega, 0.5 - p.limits.max_alpha * p.control_period, 1e-12);  // still moving: omega to 0
  s.v = 0.05;
  s.omega = 0.0;
  b = gen.brake(s, 1.0, true);  // stopped: turns toward the desired omega
  EXPECT_DOUBLE_EQ(b.v, 0.0);
  EXPECT_NEAR(b.omega, p.limits.max_alpha * p.control_period, 1e-12);
  EXPECT_DOUBLE_EQ(gen.brake(s, 1.0, false).omega, 0.0);
}

TEST(RolloutStepper, StraightRampThenHoldPastTheStoppingPoint) {
  PlannerParams p;
  TrajectoryGenerator gen(p);
  RolloutStepper r(p, gen, moving(0.5, 0.0), 1.0, 0.0);
  const int steps = rollOut(&r);
  const double ramp = 0.5 * (0.5 + 1.0) * p.control_period;
  EXPECT_NEAR(r.rampArc(), ramp, 1e-12);
  EXPECT_NEAR(r.stopArc(), ramp + gen.brakingArc(1.0, 0.0), 1e-12);
  EXPECT_NEAR(r.horizonX(), ramp + 1.0 * (p.horizon - p.control_period), 1e-9);
  EXPECT_NEAR(r.arc(), r.x(), 1e-9);  // straight along x
  EXPECT_GE(r.arc(), 1.0 * (p.horizon - p.control_period) + ramp - 1e-9);
  EXPECT_NEAR(r.yaw(), 0.0, 1e-12);
  EXPECT_GT(steps, 20);
}

TEST(RolloutStepper, CommandHoldAddsTheBlindStretchBeforeTheBraking) {
  // A dead planner sends nothing more: the base keeps the command until its cmd_vel timeout.
  PlannerParams p;
  p.command_hold = 0.5;
  TrajectoryGenerator gen(p);
  RolloutStepper r(p, gen, moving(1.0, 0.0), 1.0, 0.0);
  rollOut(&r);
  const double blind = 1.0 * (p.command_hold - p.control_period);
  EXPECT_NEAR(r.stopArc(), r.rampArc() + blind + gen.brakingArc(1.0, 0.0), 1e-12);
  EXPECT_GE(r.arc(), r.stopArc());  // checked up to the stopping point
  PlannerParams p0;  // no hold: the next command comes one period later
  TrajectoryGenerator gen0(p0);
  RolloutStepper r0(p0, gen0, moving(1.0, 0.0), 1.0, 0.0);
  rollOut(&r0);
  EXPECT_NEAR(r.stopArc() - r0.stopArc(), blind, 1e-12);
}

TEST(RolloutStepper, StopInTheRampCompletesTheRampOnly) {
  PlannerParams p;
  TrajectoryGenerator gen(p);
  RolloutStepper r(p, gen, moving(1.0, 0.0), 1.0, 0.5);
  RolloutStep st;
  ASSERT_TRUE(r.next(&st));
  r.stop();
  while (r.next(&st)) EXPECT_TRUE(r.inRamp() || r.t() <= p.control_period + 1e-12);
  EXPECT_NEAR(r.t(), p.control_period, 1e-12);
  EXPECT_NEAR(r.arc(), r.rampArc(), 1e-12);
}

TEST(RolloutStepper, CircleKeepsItsRadius) {
  PlannerParams p;
  TrajectoryGenerator gen(p);
  RolloutStepper r(p, gen, moving(0.5, 1.0), 0.5, 1.0);  // radius 0.5 around (0, 0.5)
  RolloutStep st;
  while (r.next(&st)) EXPECT_NEAR(std::hypot(r.x(), r.y() - 0.5), 0.5, 1e-9);
  EXPECT_NEAR(r.yaw(), std::remainder(r.t() * 1.0, 2 * M_PI), 1e-9);
}

TEST(RolloutStepper, TurningInPlaceEndsAtTheHorizonHeading) {
  PlannerParams p;
  TrajectoryGenerator gen(p);
  RolloutStepper r(p, gen, moving(0.0, 0.4), 0.0, 0.4);
  RolloutStep st;
  while (r.next(&st)) EXPECT_DOUBLE_EQ(st.step, 0.0);
  EXPECT_NEAR(r.yaw(), 0.4 * p.horizon, 1e-12);
  EXPECT_DOUBLE_EQ(r.arc(), 0.0);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
