// gtest: EmergencyStop (the corridor check) alone.
#include <gtest/gtest.h>

#include "hf_local_planner/emergency_stop.h"

using namespace hf_local_planner;

namespace {
std::vector<Point2> wallAt(double x) {
  std::vector<Point2> pts;
  for (double y = -2.0; y <= 2.0 + 1e-9; y += 0.05) pts.push_back({x, y});
  return pts;
}
RobotState moving(double v, double omega = 0.0) {
  RobotState s;
  s.v = v;
  s.omega = omega;
  return s;
}
}  // namespace

TEST(EmergencyStop, StopsForAWallWithinTheBrakingCorridor) {
  PlannerParams p;
  EmergencyStop e(p);
  std::string why;
  // 1 m/s: stop_distance + one period + braking = 0.1 + 0.05 + 0.25 m beyond the footprint
  EXPECT_TRUE(e.check(moving(1.0), 1.0, 0.0, wallAt(0.3 + 0.35), nullptr, &why));
  EXPECT_NE(why.find("emergency stop"), std::string::npos);
  EXPECT_FALSE(e.check(moving(1.0), 1.0, 0.0, wallAt(0.3 + 0.45), nullptr, &why));
  EXPECT_FALSE(e.check(moving(1.0), 1.0, 0.0, wallAt(-0.4), nullptr, &why));  // behind
  p.estop_braking = false;  // only the ring of stop_distance
  EmergencyStop ring(p);
  EXPECT_FALSE(ring.check(moving(1.0), 1.0, 0.0, wallAt(0.3 + 0.35), nullptr, &why));
  EXPECT_TRUE(ring.check(moving(1.0), 1.0, 0.0, wallAt(0.3 + 0.08), nullptr, &why));
}

TEST(EmergencyStop, RotatingInPlaceSweepsNothing) {
  PlannerParams p;
  EmergencyStop e(p);
  std::string why;
  EXPECT_FALSE(e.check(moving(0.0, 1.0), 0.0, 1.0, wallAt(0.35), nullptr, &why));
  EXPECT_TRUE(e.check(moving(-0.3), -0.3, 0.0, wallAt(-0.4), nullptr, &why));  // reversing toward it
}

TEST(EmergencyStop, AnArcTurningAwayIsNoReasonToStop) {
  PlannerParams p;
  EmergencyStop e(p);
  std::string why;
  std::vector<Point2> post{{0.65, -0.1}, {0.65, -0.05}, {0.65, 0.0}};  // a post ahead, a little right
  EXPECT_TRUE(e.check(moving(1.0), 1.0, 0.0, post, nullptr, &why));
  EXPECT_FALSE(e.check(moving(1.0, 2.0), 1.0, 2.0, post, nullptr, &why));  // a tight left turn misses it
  p.mode = PlannerMode::PASSTHROUGH;  // without the planner the straight corridor counts too
  EmergencyStop passthrough(p);
  EXPECT_TRUE(passthrough.check(moving(1.0, 2.0), 1.0, 2.0, post, nullptr, &why));
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
