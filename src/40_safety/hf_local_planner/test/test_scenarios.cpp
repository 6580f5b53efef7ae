// Closed-loop kinematic safety scenarios (walls, doorways, pillars, a person stepping in front; a goal
// behind the obstacle or a velocity command straight into it): zero collisions, clearance >= the
// margin, never above the velocity / acceleration limits, no emergency stop needed, and the
// scenario's own outcome (pass through / stop in front).
#include <gtest/gtest.h>

#include <cmath>

#include "hf_local_planner/safety_sim.h"

using namespace hf_local_planner;

class Scenario : public ::testing::TestWithParam<sim::Scenario> {};

TEST_P(Scenario, SafeAndSuccessful) {
  const sim::Scenario& sc = GetParam();
  const PlannerParams p = sim::loop_params();
  const sim::Result r = sim::run(sc, p);
  EXPECT_EQ(r.collisions, 0);
  EXPECT_GE(r.min_clearance, p.safety_margin);
  EXPECT_LE(r.max_speed_ratio, 1.0 + 1e-9);
  EXPECT_LE(r.max_accel_ratio, 1.0 + 1e-9);
  EXPECT_EQ(r.estops, 0u);
  if (sc.expect == sim::Scenario::PASS) {
    EXPECT_TRUE(r.passed) << "did not pass x=" << sc.pass_x << ", ended at " << r.final_x << "," << r.final_y;
  }
  if (sc.expect == sim::Scenario::STOP) {
    EXPECT_TRUE(r.stopped) << "still moving at " << r.final_v;
  }
}

INSTANTIATE_TEST_SUITE_P(Loop, Scenario, ::testing::ValuesIn(sim::scenarios()),
                         [](const ::testing::TestParamInfo<sim::Scenario>& i) { return i.param.name; });

// The ablation without path planning keeps the emergency stop and the limits.
TEST(PassthroughLoop, LimitsHold) {
  PlannerParams p = sim::loop_params();
  p.mode = PlannerMode::PASSTHROUGH;
  for (const auto& sc : sim::scenarios()) {
    const sim::Result r = sim::run(sc, p);
    EXPECT_LE(r.max_speed_ratio, 1.0 + 1e-9) << sc.name;
  }
}

// Noisy lidar (2 cm std-dev per point, 20 % dropouts): still no collision; the clearance to the true
// surfaces may fall below the margin by about the noise (the margin is kept to the measured points).
TEST(NoisyLoop, NoCollisionWithNoisyPoints) {
  const PlannerParams p = sim::loop_params();
  int n = 0;
  for (auto sc : sim::scenarios()) {
    if (sc.name != "pillars_goal" && sc.name != "narrow_doorway_centred_goal" && sc.name != "person_velocity" &&
        sc.name != "wall_velocity")
      continue;
    sc.noise = 0.02;
    sc.dropout = 0.2;
    const sim::Result r = sim::run(sc, p);
    ++n;
    EXPECT_EQ(r.collisions, 0) << sc.name;
    EXPECT_GE(r.min_clearance, p.safety_margin - 3 * sc.noise) << sc.name;
    EXPECT_LE(r.max_speed_ratio, 1.0 + 1e-9) << sc.name;
    if (sc.expect == sim::Scenario::PASS) EXPECT_TRUE(r.passed) << sc.name;
  }
  EXPECT_EQ(n, 4);
}

// A wall straight ahead at 1 m/s with the margin raised to 0.4 m: the clearance follows the parameter.
TEST(MarginLoop, ClearanceFollowsTheMargin) {
  PlannerParams p = sim::loop_params();
  p.safety_margin = 0.4;
  for (const auto& sc : sim::scenarios()) {
    if (sc.name != "wall_velocity" && sc.name != "pillars_goal") continue;
    const sim::Result r = sim::run(sc, p);
    EXPECT_EQ(r.collisions, 0) << sc.name;
    EXPECT_GE(r.min_clearance, 0.4) << sc.name;
  }
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}

// Recovery inside the margin: a robot that starts 0.1 m from a wall (margin 0.25 m) must not stand
// still. With a goal along the wall it moves, never closer than 0.1 m - recovery_eps (and never below
// recovery_min_clearance), and regains the margin; commanded straight into the wall it stays put.
namespace {
sim::Scenario wall_start(const std::string& name) {
  sim::Scenario s;
  s.name = name;
  s.walls = {{-2.0, 0.4, 8.0, 0.4}};  // footprint 0.3 at y = 0: clearance 0.1 m
  s.start_v = 0.0;
  s.duration = 8.0;
  return s;
}

// the same start with a goal 5 m along the wall
sim::Scenario wall_start_goal(const std::string& name, double start_yaw = 0.0) {
  sim::Scenario s = wall_start(name);
  s.start_yaw = start_yaw;
  s.kind = Request::GOAL;
  s.goal_x = 5.0;
  s.goal_y = 0.0;
  return s;
}
}  // namespace

TEST(Recovery, GoalAlongWallMovesAndRegainsClearance) {
  const sim::Scenario s = wall_start_goal("recovery_goal_along_wall");
  const PlannerParams p = sim::loop_params();
  const sim::Result r = sim::run(s, p);
  EXPECT_EQ(r.collisions, 0);
  EXPECT_GE(r.min_clearance, 0.1 - p.recovery_eps - 1e-3);
  EXPECT_GE(r.min_clearance, p.recovery_min_clearance);
  EXPECT_GT(r.final_x, 3.5) << "stalled next to the wall: ended at " << r.final_x << "," << r.final_y;
  const double c_end = sim::obstacle_distance(s, s.duration, r.final_x, r.final_y) - p.footprint_radius;
  EXPECT_GE(c_end, p.safety_margin - 0.01) << "margin not regained";
  EXPECT_LE(r.max_speed_ratio, 1.0 + 1e-9);
  EXPECT_LE(r.max_accel_ratio, 1.0 + 1e-9);
}

// Facing 0.5 rad toward the wall at 0.1 m: the e-stop would veto every forward command (wall points
// within stop_distance ahead), so the planner must turn in place first instead of choosing forward
// commands that the e-stop zeroes (omega included) forever.
TEST(Recovery, FacingTheWallTurnsAwayThenMoves) {
  const sim::Scenario s = wall_start_goal("recovery_facing_wall", 0.5);
  const PlannerParams p = sim::loop_params();
  const sim::Result r = sim::run(s, p);
  EXPECT_EQ(r.collisions, 0);
  EXPECT_GE(r.min_clearance, 0.1 - p.recovery_eps - 1e-3);
  EXPECT_GT(r.final_x, 1.0) << "stuck facing the wall: ended at " << r.final_x << "," << r.final_y;
}

TEST(Recovery, CommandedIntoWallStaysStopped) {
  sim::Scenario s = wall_start("recovery_into_wall");
  s.start_yaw = M_PI / 2;  // facing the wall
  s.kind = Request::VELOCITY;
  s.req_v = 1.0;
  s.req_omega = 0.0;
  const PlannerParams p = sim::loop_params();
  const sim::Result r = sim::run(s, p);
  EXPECT_EQ(r.collisions, 0);
  EXPECT_GE(r.min_clearance, 0.1 - 0.003);  // never closer than at the start (end-of-rollout rule)
  EXPECT_LE(r.final_y, 0.003) << "crept toward the wall";
  EXPECT_NEAR(r.final_x, 0.0, 0.05);
  EXPECT_TRUE(r.stopped) << "moving at " << r.final_v;
}

// Without the eps dip the robot still leaves the wall: it backs off first (the end-of-rollout rule allows
// moving away). Before the scores were limited to the horizon, this stalled at x ~ 0.005 m, because a
// creeping rollout (extended far past the horizon to its stopping point) outscored every real motion.
TEST(Recovery, WithoutEpsTheRobotStillLeaves) {
  const sim::Scenario s = wall_start_goal("recovery_no_eps");
  PlannerParams p = sim::loop_params();
  p.recovery_eps = 0.0;
  const sim::Result r = sim::run(s, p);
  EXPECT_EQ(r.collisions, 0);
  EXPECT_GE(r.min_clearance, 0.1 - 1e-3);
  EXPECT_GT(r.final_x, 3.0) << "stalled next to the wall: ended at " << r.final_x << "," << r.final_y;
}

// A goal inside the inflated footprint (a person standing 0.2 m from a wall): the robot drives to the free
// cells beside it and stops there, outside the margin, instead of pushing into the penalty zone. Without
// snapping (goal_snap_radius 0) it ends closer to the wall.
TEST(GoalSnap, GoalBesideAWallIsReachedAtTheFreeCells) {
  sim::Scenario s;
  s.name = "goal_beside_wall";
  s.walls = {{-2.0, 1.0, 8.0, 1.0}};
  s.start_v = 0.0;
  s.kind = Request::GOAL;
  s.goal_x = 3.0;
  s.goal_y = 0.8;
  s.duration = 10.0;
  PlannerParams p = sim::loop_params();
  const sim::Result r = sim::run(s, p);
  EXPECT_EQ(r.collisions, 0);
  EXPECT_GE(r.min_clearance, p.safety_margin - 0.02);
  EXPECT_NEAR(r.final_x, 3.0, 0.4) << r.final_x << "," << r.final_y;
  EXPECT_TRUE(r.stopped) << "moving at " << r.final_v;
  p.goal_snap_radius = 0.0;
  const sim::Result r0 = sim::run(s, p);
  EXPECT_EQ(r0.collisions, 0);
  EXPECT_GT(r.min_clearance, r0.min_clearance + 0.05) << "snapping kept no more room than pushing into the zone";
}

// A person stands in the near doorway for 4 s, then walks off behind the wall; the far door is 3.25 m to the
// side. Told where the person is (set_people, nav_people_radius), the robot waits at the near door and
// goes through it when the person has left; treating the person as furniture, the navigation function
// sends it to the far door, which takes longer. Both keep the margin to the person.
sim::Scenario doorway_person(bool detected) {
  sim::Scenario s;
  s.name = detected ? "doorway_person_detected" : "doorway_person_as_obstacle";
  for (double dx : {-0.05, 0.05}) {
    s.walls.push_back({2.5 + dx, -6.0, 2.5 + dx, -0.75});
    s.walls.push_back({2.5 + dx, 0.75, 2.5 + dx, 2.5});
    s.walls.push_back({2.5 + dx, 4.0, 2.5 + dx, 6.0});
  }
  s.person = {{0.0, 2.5, 0.0}, {4.0, 2.5, 0.0}, {6.0, 3.8, -2.4}};
  s.person_detected = detected;
  s.start_v = 0.0;
  s.kind = Request::GOAL;
  s.goal_x = 6.0;
  s.goal_y = 0.0;
  s.duration = 14.0;
  s.expect = sim::Scenario::PASS;
  s.pass_x = 4.0;
  return s;
}

TEST(PeopleInNavigation, ADetectedPersonInTheDoorwayIsWaitedFor) {
  PlannerParams p = sim::loop_params();
  p.nav_people_radius = 0.5;
  const sim::Result aware = sim::run(doorway_person(true), p);
  EXPECT_EQ(aware.collisions, 0);
  EXPECT_GE(aware.min_clearance, p.safety_margin - 0.02);
  ASSERT_TRUE(aware.passed) << "ended at " << aware.final_x << "," << aware.final_y;
  EXPECT_LT(std::fabs(aware.y_at_pass), 1.0) << "went through the far door";
  const sim::Result furniture = sim::run(doorway_person(false), p);
  EXPECT_EQ(furniture.collisions, 0);
  const double t_furniture = furniture.passed ? furniture.pass_time : 1e9;
  EXPECT_LT(aware.pass_time + 0.5, t_furniture) << "aware " << aware.pass_time << " s at y=" << aware.y_at_pass
                                                << ", as furniture " << furniture.pass_time << " s at y="
                                                << furniture.y_at_pass;
  // without nav_people_radius the detections change nothing
  p.nav_people_radius = 0.0;
  const sim::Result off = sim::run(doorway_person(true), p);
  EXPECT_NEAR(off.pass_time, furniture.pass_time, 1e-9);
}
