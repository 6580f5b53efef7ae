// gtest: PeopleTracker (association, velocity fit) and WalkingPeople (discs) alone.
#include <gtest/gtest.h>

#include <cmath>

#include "hf_local_planner/people_tracker.h"
#include "hf_local_planner/walking_people.h"

using namespace hf_local_planner;

namespace {
PlannerParams walking() {
  PlannerParams p;
  p.people_predict_decel = 1.0;
  return p;
}
}  // namespace

TEST(PeopleTracker, FitsTheWalkingSpeed) {
  const PlannerParams p = walking();
  PeopleTracker t(p);
  for (int k = 0; k <= 10; ++k) t.set({{1.0 + 0.1 * k, 0.0}, {0.0, 3.0}}, 0.1 * k);  // 1 m/s and standing
  ASSERT_EQ(t.tracks().size(), 2u);
  const PersonTrack& a = t.tracks()[0].x > 1.5 ? t.tracks()[0] : t.tracks()[1];
  const PersonTrack& b = t.tracks()[0].x > 1.5 ? t.tracks()[1] : t.tracks()[0];
  EXPECT_NEAR(a.vx, 1.0, 1e-6);
  EXPECT_NEAR(a.vy, 0.0, 1e-6);
  EXPECT_NEAR(std::hypot(b.vx, b.vy), 0.0, 1e-9);
}

TEST(PeopleTracker, MergesTwoCamerasAndForgetsAfterAGap) {
  const PlannerParams p = walking();
  PeopleTracker t(p);
  t.set({{1.0, 0.0}, {1.2, 0.0}}, 0.0);  // one person seen twice
  ASSERT_EQ(t.tracks().size(), 1u);
  EXPECT_NEAR(t.tracks()[0].x, 1.1, 1e-12);
  const uint64_t v = t.version();
  t.set({{1.0, 0.0}, {1.2, 0.0}}, 0.0);  // the same frame again
  EXPECT_EQ(t.version(), v);
  t.set({{3.0, 0.0}}, 5.0);  // after a gap: a new track, no history
  ASSERT_EQ(t.tracks().size(), 1u);
  EXPECT_EQ(t.tracks()[0].history.size(), 1u);
}

TEST(PeopleTracker, NoTracksWithoutPrediction) {
  PlannerParams p;  // people_predict_decel = 0
  PeopleTracker t(p);
  t.set({{1.0, 0.0}}, 0.0);
  EXPECT_TRUE(t.tracks().empty());
  EXPECT_EQ(t.centres().size(), 1u);
  EXPECT_TRUE(t.fresh(0.3));
  EXPECT_FALSE(t.fresh(1.0));
}

TEST(WalkingPeople, CarriesTheirPointsAndBrakes) {
  const PlannerParams p = walking();
  PeopleTracker t(p);
  for (int k = 0; k <= 10; ++k) t.set({{2.0 - 0.1 * k, 0.0}}, 0.1 * k);  // walking at the robot, 1 m/s
  LocalObstacles obs(p, 5.0);
  std::vector<Point2> pts{{3.0, 3.0}};
  for (int i = 0; i < 12; ++i) pts.push_back({1.0 + 0.2 * std::cos(i * 0.52), 0.2 * std::sin(i * 0.52)});
  obs.set(pts, 1.0);
  obs.prepareGrid(0, 0);
  WalkingPeople w(p);
  ASSERT_TRUE(w.prepare(1.0, 0.0, 0.0, t, obs));
  ASSERT_EQ(w.discs().size(), 1u);
  EXPECT_NEAR(w.discs()[0].radius, 0.2, 1e-9);
  EXPECT_NEAR(w.discs()[0].speed, 1.0, 1e-6);
  // braking at 1 m/s^2 from 1 m/s: 0.5 m, then standing
  EXPECT_NEAR(w.discCentre(w.discs()[0], 0.5).x, 1.0 - (0.5 - 0.125), 1e-6);
  EXPECT_NEAR(w.discCentre(w.discs()[0], 3.0).x, 0.5, 1e-6);
  EXPECT_NEAR(w.distance(0.0, 0.0, 0.0), 0.8, 1e-6);
  EXPECT_NEAR(w.segmentDistance(0.0, -1.0, 0.0, 1.0, 3.0), 0.3, 1e-6);
  // the static grid keeps only the far point
  EXPECT_GT(w.grid().distance(1.0, 0.0), 2.0);
  EXPECT_FALSE(w.prepare(5.0, 0.0, 0.0, t, obs));  // the detections are stale
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
