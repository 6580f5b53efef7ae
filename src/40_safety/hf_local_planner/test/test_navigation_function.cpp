// gtest: NavigationFunction and GoalDistance alone.
#include <gtest/gtest.h>

#include <cmath>

#include "hf_local_planner/local_obstacles.h"
#include "hf_local_planner/navigation_function.h"

using namespace hf_local_planner;

namespace {
std::vector<Point2> wallWithGap(double x, double gap_lo, double gap_hi) {
  std::vector<Point2> pts;
  for (double y = -4.0; y <= 4.0 + 1e-9; y += 0.05)
    if (y < gap_lo || y > gap_hi) pts.push_back({x, y});
  return pts;
}
}  // namespace

TEST(NavigationFunction, FreeSpaceIsTheStraightDistance) {
  PlannerParams p;
  LocalObstacles obs(p, 6.0);
  obs.set(std::vector<Point2>{{10.0, 10.0}}, 0.0);
  obs.prepareGrid(0, 0);
  NavigationFunction nav(p);
  nav.build(3.0, 0.0, obs, nullptr);
  EXPECT_NEAR(nav.value(0.0, 0.0), 3.0, 0.15);
  EXPECT_NEAR(nav.value(3.0, 0.0), 0.0, 0.2);  // interpolated between cell centres
  const Point2 c = nav.carrot(0.0, 0.0, 1.0);
  EXPECT_NEAR(c.x, 1.0, 0.15);
  EXPECT_NEAR(c.y, 0.0, 0.1);
  EXPECT_FALSE(nav.snapped());
}

TEST(NavigationFunction, PathGoesThroughTheGap) {
  PlannerParams p;
  LocalObstacles obs(p, 6.0);
  obs.set(wallWithGap(1.5, 1.0, 2.5), 0.0);  // the gap at y in (1, 2.5)
  obs.prepareGrid(0, 0);
  NavigationFunction nav(p);
  nav.build(3.0, 0.0, obs, nullptr);
  EXPECT_GT(nav.value(0.0, 0.0), 3.0 + 1.0);  // round the wall
  Point2 c{0, 0};
  for (int i = 0; i < 2; ++i) c = nav.carrot(c.x, c.y, 1.0);
  EXPECT_GT(c.y, 0.5);  // heading for the gap
}

TEST(NavigationFunction, GoalInsideTheFootprintSnapsToFreeCells) {
  PlannerParams p;
  LocalObstacles obs(p, 6.0);
  obs.set(wallWithGap(2.0, 10.0, 11.0), 0.0);
  obs.prepareGrid(0, 0);
  NavigationFunction nav(p);
  nav.build(2.1, 0.0, obs, nullptr);  // behind the wall's surface
  EXPECT_TRUE(nav.snapped());
  p.goal_snap_radius = 0.0;
  NavigationFunction plain(p);
  plain.build(2.1, 0.0, obs, nullptr);
  EXPECT_FALSE(plain.snapped());
}

TEST(GoalDistance, StraightWithoutANavigationFunction) {
  const Request g = Request::goal(3.0, 4.0, 0.0);
  EXPECT_DOUBLE_EQ(GoalDistance(g, nullptr)(0.0, 0.0), 5.0);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
