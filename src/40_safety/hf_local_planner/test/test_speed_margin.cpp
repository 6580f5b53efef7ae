// The speed-scaled margin (safety_margin_min .. safety_margin over 0 .. margin_full_speed) in closed loop:
// the 0.6 m robot passes a 0.80 m and a 1.05 m door slowly (a constant 0.20 m margin leaves it 0.025 m at
// a 1.05 m door), it never closes in on a wall with less than its speed's margin, never comes below the
// minimum padding, and a detected person keeps the full margin at every speed.
#include <gtest/gtest.h>

#include <cmath>

#include "hf_local_planner/safety_sim.h"

using namespace hf_local_planner;

namespace {
// The bringup's planner (hf_bringup/config/hf_local_planner.yaml) as far as the margin goes; the goal
// controller at the bringup's 1.5 m/s (the built-in scenarios are laid out for their 1 m/s).
PlannerParams scaledParams(double goal_max_v = 1.5) {
  PlannerParams p = sim::loop_params();
  p.safety_margin = 0.20;
  p.stop_distance = 0.10;
  p.safety_margin_min = 0.05;
  p.margin_full_speed = 0.6;
  p.w_centring = 0.6;
  p.command_hold = 0.5;
  p.goal_max_v = goal_max_v;
  return p;
}

// A door of `width` in a 0.1 m thick wall at x = 4 (centred on y = 0), a goal 3 m behind it.
sim::Scenario door(double width, double start_y) {
  sim::Scenario s;
  s.name = "door";
  for (double dx : {-0.05, 0.05}) {
    s.walls.push_back({4.0 + dx, -10.0, 4.0 + dx, -0.5 * width});
    s.walls.push_back({4.0 + dx, 0.5 * width, 4.0 + dx, 10.0});
  }
  // the jamb faces (the lidar sees the door's edges, not only the wall's ends)
  for (double y : {-0.5 * width, 0.5 * width}) s.walls.push_back({3.95, y, 4.05, y});
  s.start_y = start_y;
  s.start_v = 1.0;
  s.kind = Request::GOAL;
  s.goal_x = 7.0;
  s.goal_y = 0.0;
  s.duration = 25.0;
  s.expect = sim::Scenario::PASS;
  s.pass_x = 5.0;
  return s;
}

// The sampling slack between the lidar points (5 cm apart) and the true surfaces.
constexpr double kSampling = 0.01;
}  // namespace

TEST(SpeedMargin, MarginRisesWithSpeedBetweenTheBounds) {
  const PlannerParams p = scaledParams();
  EXPECT_DOUBLE_EQ(p.marginAt(0.0), 0.05);
  EXPECT_DOUBLE_EQ(p.marginAt(0.3), 0.125);
  EXPECT_DOUBLE_EQ(p.marginAt(0.6), 0.20);
  EXPECT_DOUBLE_EQ(p.marginAt(1.6), 0.20);
  for (double v = -2.0; v <= 2.0; v += 0.01) {
    EXPECT_GE(p.marginAt(v), p.safety_margin_min);
    EXPECT_LE(p.marginAt(v), p.safety_margin);
  }
  PlannerParams off = p;
  off.safety_margin_min = 0.0;  // off: a constant margin
  EXPECT_DOUBLE_EQ(off.marginAt(0.0), 0.20);
  off.safety_margin_min = off.safety_margin;  // the same
  EXPECT_DOUBLE_EQ(off.marginAt(0.0), 0.20);
  EXPECT_THROW(parseParams({{"safety_margin_min", ParamValue(0.3)}, {"safety_margin", ParamValue(0.2)}}), ParamError);
  EXPECT_THROW(parseParams({{"safety_margin_min", ParamValue(-0.01)}}), ParamError);
  EXPECT_THROW(parseParams({{"safety_margin_min", ParamValue(0.005)}}), ParamError);  // 0 (off) or >= 1 cm
  EXPECT_NO_THROW(parseParams({{"safety_margin_min", ParamValue(0.05)}, {"safety_margin", ParamValue(0.2)}}));
}

// (1) the 1.05 m door of lab_doors and a 0.80 m interior door: through, slowly, without contact.
TEST(SpeedMargin, PassesNarrowDoorsSlowly) {
  const PlannerParams p = scaledParams();
  for (double width : {1.05, 0.80}) {
    for (double start_y : {0.0, 0.3}) {
      const sim::Result r = sim::run(door(width, start_y), p);
      SCOPED_TRACE(testing::Message() << "door " << width << " m, start y " << start_y);
      EXPECT_TRUE(r.passed) << "ended at " << r.final_x << "," << r.final_y;
      EXPECT_EQ(r.collisions, 0);
      EXPECT_EQ(r.estops, 0u);
      // approaching the jambs it is as slow as the clearance there allows
      EXPECT_GE(r.min_margin_excess, -kSampling);
      EXPECT_GE(r.min_clearance, p.safety_margin_min - kSampling);
      EXPECT_LT(std::fabs(r.y_at_pass), 0.15);  // through the middle
    }
  }
}

// The 0.80 m door with a constant 0.20 m margin: the robot stops in front of it (the test above can fail).
TEST(SpeedMargin, ConstantMarginStopsAtTheDoor) {
  PlannerParams p = scaledParams();
  p.safety_margin_min = 0.0;
  const sim::Result r = sim::run(door(0.80, 0.0), p);
  EXPECT_FALSE(r.passed);
  EXPECT_EQ(r.collisions, 0);
}

// (2) at speed the full margin: every built-in scenario (walls, doorways, pillars, corridor, person)
// keeps its outcome, and the robot never closes in on a wall with less than the margin of its speed.
TEST(SpeedMargin, NeverCloserThanTheSpeedsMargin) {
  const PlannerParams p = scaledParams(sim::loop_params().goal_max_v);
  for (const auto& sc : sim::scenarios()) {
    const sim::Result r = sim::run(sc, p);
    SCOPED_TRACE(sc.name);
    EXPECT_EQ(r.collisions, 0);
    EXPECT_EQ(r.estops, 0u);
    EXPECT_GE(r.min_margin_excess, -kSampling);
    EXPECT_LE(r.max_speed_ratio, 1.0 + 1e-9);
    EXPECT_LE(r.max_accel_ratio, 1.0 + 1e-9);
    if (sc.expect == sim::Scenario::PASS) EXPECT_TRUE(r.passed);
    if (sc.expect == sim::Scenario::STOP) EXPECT_TRUE(r.stopped);
  }
}

// (3) the floor: a slow request straight into a wall (and obliquely along it) never brings the footprint
// closer than safety_margin_min, however long it is held.
TEST(SpeedMargin, NeverBelowTheMinimumPadding) {
  const PlannerParams p = scaledParams();
  for (double yaw : {0.0, 0.3, 1.2}) {
    for (double req_v : {0.05, 0.3, 1.0}) {
      sim::Scenario s;
      s.name = "wall_crawl";
      s.walls.push_back({2.0, -10.0, 2.0, 10.0});
      s.start_yaw = yaw;
      s.start_v = 0.0;
      s.req_v = req_v;
      s.duration = 20.0;
      const sim::Result r = sim::run(s, p);
      SCOPED_TRACE(testing::Message() << "yaw " << yaw << ", request " << req_v << " m/s");
      EXPECT_EQ(r.collisions, 0);
      EXPECT_GE(r.min_clearance, p.safety_margin_min - kSampling);
      EXPECT_GE(r.min_margin_excess, -kSampling);
    }
  }
}

// People keep the full margin at every speed: a detected person standing in the way of a slow request
// is kept at safety_margin, furniture of the same size at the speed's margin.
TEST(SpeedMargin, DetectedPeopleKeepTheFullMargin) {
  const PlannerParams p = scaledParams();
  sim::Scenario s;
  s.name = "person_crawl";
  s.person = {{0.0, 2.5, 0.0}};
  s.start_v = 0.0;
  s.req_v = 0.2;
  s.duration = 20.0;
  s.person_detected = true;
  const sim::Result person = sim::run(s, p);
  EXPECT_EQ(person.collisions, 0);
  EXPECT_GE(person.min_person_clearance, p.safety_margin - kSampling);
  EXPECT_TRUE(person.stopped);
  s.person_detected = false;  // the same body, not detected: an obstacle like a pillar
  const sim::Result pillar = sim::run(s, p);
  EXPECT_EQ(pillar.collisions, 0);
  EXPECT_LT(pillar.min_person_clearance, p.safety_margin - 0.05);
  EXPECT_GE(pillar.min_person_clearance, p.safety_margin_min - kSampling);
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
