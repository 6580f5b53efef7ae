// gtest: each critic alone, on hand-made trajectories.
#include <gtest/gtest.h>

#include <cmath>

#include "hf_local_planner/critics/braking_feasibility_critic.h"
#include "hf_local_planner/critics/clearance_critic.h"
#include "hf_local_planner/critics/command_tracking_critic.h"
#include "hf_local_planner/critics/progress_critic.h"
#include "hf_local_planner/critics/recovery_critic.h"

using namespace hf_local_planner;

namespace {
Trajectory straight(double v, double contact_arc, double stop_arc) {
  Trajectory t;
  t.v = v;
  t.contact_arc = contact_arc;
  t.stop_arc = stop_arc;
  t.time_to_contact = 1.5;
  return t;
}
}  // namespace

TEST(BrakingFeasibilityCritic, VetoesWhatCannotStopBeforeContact) {
  BrakingFeasibilityCritic c;
  double score = 0;
  EXPECT_TRUE(c.score(straight(1.0, kInf, 0.3), &score));
  EXPECT_TRUE(c.score(straight(1.0, 0.3, 0.3), &score));
  EXPECT_FALSE(c.score(straight(1.0, 0.29, 0.3), &score));
  EXPECT_DOUBLE_EQ(score, 0.0);  // a veto, never a term
  c.setBlockedDirections(true, false);
  EXPECT_FALSE(c.score(straight(0.5, kInf, 0.1), &score));
  EXPECT_TRUE(c.score(straight(-0.2, kInf, 0.1), &score));
  EXPECT_TRUE(c.score(straight(0.0, kInf, 0.0), &score));
}

TEST(CommandTrackingCritic, PrefersTheNominalAndTheCurrentVelocity) {
  PlannerParams p;
  CommandTrackingCritic c(p);
  RobotState s;
  s.v = 1.0;
  c.setTarget({1.0, 0.0}, {0.9, 1.06, -0.15, 0.15}, s);
  double at = 0, off = 0;
  EXPECT_TRUE(c.score(straight(1.0, kInf, 0), &at));
  EXPECT_DOUBLE_EQ(at, p.w_velocity + p.w_smoothness);
  Trajectory t = straight(0.9, kInf, 0);
  t.omega = 0.15;
  EXPECT_TRUE(c.score(t, &off));
  EXPECT_LT(off, at);
  EXPECT_NEAR(c.deviation(0.9, 0.15), std::hypot(0.1 / 0.16, 0.15 / 0.3), 1e-12);
}

TEST(ClearanceCritic, CapsTheClearanceAndRewardsTimeToContact) {
  PlannerParams p;
  ClearanceCritic c(p);
  Trajectory t = straight(1.0, kInf, 0);
  double a = 0, b = 0, d = 0;
  t.min_clearance = 5.0;  // beyond the cap
  c.score(t, &a);
  EXPECT_DOUBLE_EQ(a, p.w_clearance + p.w_ttc);
  t.min_clearance = 0.5 * p.clearance_cap;
  c.score(t, &b);
  EXPECT_NEAR(b, 0.5 * p.w_clearance + p.w_ttc, 1e-12);
  t.time_to_contact = 0.5 * p.horizon;
  c.score(t, &d);
  EXPECT_NEAR(d, 0.5 * p.w_clearance + 0.5 * p.w_ttc, 1e-12);
}

TEST(ProgressCritic, RewardsGettingCloserWithinTheHorizon) {
  PlannerParams p;
  ProgressCritic c(p);
  const Request g = Request::goal(3.0, 0.0, 0.0);
  const GoalDistance d(g, nullptr);
  c.setGoal(&d, 0.0, 0.0);
  Trajectory t = straight(1.0, kInf, 0);
  t.samples = {{0, 0, 0}, {0.5, 0, 0.5}, {1.0, 0, 1.0}, {2.5, 0, 2.5}};  // the last beyond the horizon
  t.horizon_x = 1.5;
  EXPECT_DOUBLE_EQ(ProgressCritic::minGoalDistance(t, d, p.horizon), 1.5);
  double s = 0;
  c.score(t, &s);
  EXPECT_NEAR(s, p.w_progress * 1.5 / (p.limits.max_v * p.horizon), 1e-12);
  t.contact = true;  // contact before the horizon: the horizon pose does not count
  t.time_to_contact = 1.2;
  EXPECT_DOUBLE_EQ(ProgressCritic::minGoalDistance(t, d, p.horizon), 2.0);
  c.setGoal(nullptr, 0.0, 0.0);
  double none = 0;
  c.score(t, &none);
  EXPECT_DOUBLE_EQ(none, 0.0);
}

TEST(RecoveryCritic, InsideTheMarginEndNoCloserAndGainClearance) {
  PlannerParams p;
  RecoveryCritic c(p);
  Trajectory t = straight(0.3, kInf, 0);
  double s = 0;
  EXPECT_TRUE(c.score(t, &s));  // not recovering: nothing
  EXPECT_DOUBLE_EQ(s, 0.0);
  t.recovering = true;
  t.arc = 0.3;
  t.clearance_gain = -0.01;
  EXPECT_FALSE(c.score(t, &s));
  t.clearance_gain = -0.001;  // the ripple of sampled surfaces
  t.horizon_gain = 0.2;
  EXPECT_TRUE(c.score(t, &s));
  EXPECT_NEAR(s, p.w_recovery * 0.2 / p.clearance_cap, 1e-12);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
