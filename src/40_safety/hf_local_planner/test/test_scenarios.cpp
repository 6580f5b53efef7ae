// Closed-loop kinematic safety scenarios (walls, doorways, pillars, a person stepping in front; a goal
// behind the obstacle or a velocity command straight into it): zero collisions, clearance >= the
// margin, never above the velocity / acceleration limits, no emergency stop needed, and the
// scenario's own outcome (pass through / stop in front).
#include <gtest/gtest.h>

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
