// gtests for ObstacleMap: occupied voxels appear, a moving obstacle clears by ray casting, rolling window,
// 2D projection, and the real/generated Mid-360 pattern in the synthetic office.
#include <gtest/gtest.h>

#include <cmath>

#include "hf_obstacle_map/cloud_filter.h"
#include "hf_obstacle_map/obstacle_map.h"
#include "hf_obstacle_map/synthetic_scan.h"

using namespace hf_obstacle_map;

namespace {
const Eigen::Vector3f kSensor(0.f, 0.f, 0.55f);  // lidar in base_link; robot at the odom origin

struct Pipeline {
  CloudFilter filter{FilterParams{}};
  ObstacleMap map{MapParams{}};
  std::vector<Ray2> pattern = generatedMid360Pattern(200000);
  std::size_t offset = 0;
  // One 20k-point scan of `scene` from a robot at (x, y) (no rotation): filter, shift to odom, insert.
  UpdateStats scan(const Scene& scene, float x = 0.f, float y = 0.f) {
    const Eigen::Vector3f origin = kSensor + Eigen::Vector3f(x, y, 0.f);
    Cloud raw = simulateScan(scene, pattern, offset, 20000, origin);
    offset += 20000;
    Eigen::Isometry3f T = Eigen::Isometry3f::Identity();
    T.translation() = kSensor;
    Cloud obst, clear;
    filter.apply(raw, T, obst, &clear);
    for (auto& p : obst.points) { p.x += x; p.y += y; }
    for (auto& p : clear.points) { p.x += x; p.y += y; }
    return map.update(obst, &clear, origin, Eigen::Vector2f(x, y));
  }
};

// Count of 2D obstacle cells within `r` of (x, y).
std::size_t cellsNear(const ObstacleMap& m, float x, float y, float r) {
  std::size_t n = 0;
  for (const auto& c : m.obstacles2d())
    if (std::hypot(c.x() - x, c.y() - y) < r) ++n;
  return n;
}
}  // namespace

TEST(ObstacleMap, PersonAppearsThenMovesAwayAndClears) {
  Pipeline pl;
  Scene scene;  // empty room 10 x 8 x 2.6 m
  for (int i = 0; i < 3; ++i) pl.scan(scene);
  EXPECT_EQ(cellsNear(pl.map, 2.f, 0.f, 0.5f), 0u) << "empty room: nothing at the person's place yet";
  // A person (cylinder r 0.22 m) stands 2 m ahead.
  scene.cylinders.push_back(SceneCylinder{2.f, 0.f, 0.22f, 1.75f});
  for (int i = 0; i < 5; ++i) pl.scan(scene);
  EXPECT_GT(cellsNear(pl.map, 2.f, 0.f, 0.4f), 3u) << "the person must show up as obstacle cells";
  EXPECT_TRUE(pl.map.isOccupied(Eigen::Vector3f(1.8f, 0.f, 0.55f)) || pl.map.isOccupied(Eigen::Vector3f(1.75f, 0.f, 0.55f)) ||
              cellsNear(pl.map, 1.8f, 0.f, 0.15f) > 0);
  // The person walks away to the side: the rays to the wall behind clear the old voxels.
  scene.cylinders.back() = SceneCylinder{2.f, 3.f, 0.22f, 1.75f};
  int scans_to_clear = -1;
  for (int i = 0; i < 20; ++i) {
    pl.scan(scene);
    if (cellsNear(pl.map, 2.f, 0.f, 0.4f) == 0) { scans_to_clear = i + 1; break; }
  }
  EXPECT_GT(scans_to_clear, 0) << "old person voxels never cleared";
  EXPECT_LE(scans_to_clear, 10) << "clearing took " << scans_to_clear << " scans (> 1 s at 10 Hz)";
  EXPECT_GT(cellsNear(pl.map, 2.f, 3.f, 0.4f), 3u) << "the person's new place must be occupied";
}

TEST(ObstacleMap, WallsOccupiedGroundAndCeilingNot) {
  Pipeline pl;
  Scene scene;
  for (int i = 0; i < 3; ++i) pl.scan(scene);
  // The front wall (x = 5) is an obstacle; nothing is published inside the room away from walls.
  EXPECT_GT(cellsNear(pl.map, 5.f, 0.f, 0.5f), 3u);
  EXPECT_EQ(cellsNear(pl.map, 0.f, 0.f, 3.5f), 0u) << "floor/ceiling hits must not become obstacles";
  for (const auto& v : pl.map.occupiedVoxels()) {
    EXPECT_GE(v.z(), 0.0f);
    EXPECT_LE(v.z(), 1.95f);
  }
}

TEST(ObstacleMap, RollingWindowDeletesFarVoxels) {
  MapParams mp;
  mp.map_radius = 3.0;
  mp.prune_every = 1;
  ObstacleMap map(mp);
  Cloud obst;
  obst.push_back(pcl::PointXYZ(2.0f, 0.f, 0.5f));
  obst.push_back(pcl::PointXYZ(2.0f, 0.5f, 0.5f));
  const Eigen::Vector3f origin(0.f, 0.f, 0.55f);
  for (int i = 0; i < 3; ++i) map.update(obst, nullptr, origin, Eigen::Vector2f(0.f, 0.f));
  EXPECT_EQ(map.obstacles2d().size(), 2u);
  // The robot moved 6 m away (no scan of the old place): the old voxels are forgotten.
  Cloud none;
  const UpdateStats st = map.update(none, nullptr, Eigen::Vector3f(8.f, 0.f, 0.55f), Eigen::Vector2f(8.f, 0.f));
  EXPECT_GT(st.pruned, 0u);
  EXPECT_EQ(map.obstacles2d().size(), 0u);
  for (auto it = map.tree().begin_leafs(); it != map.tree().end_leafs(); ++it)
    EXPECT_LT(std::hypot(it.getX() - 8.0, it.getY()), 3.0 + it.getSize());
}

TEST(ObstacleMap, ProjectionIsUniquePerCellAndOnTheGrid) {
  ObstacleMap map(MapParams{});
  Cloud obst;  // a pole: many heights at one xy
  for (int k = 0; k < 15; ++k) obst.push_back(pcl::PointXYZ(1.52f, -0.73f, 0.1f + 0.1f * k));
  for (int i = 0; i < 3; ++i) map.update(obst, nullptr, Eigen::Vector3f(0.f, 0.f, 0.55f), Eigen::Vector2f::Zero());
  const auto cells = map.obstacles2d();
  ASSERT_EQ(cells.size(), 1u);
  EXPECT_NEAR(cells[0].x(), 1.55f, 0.051f);
  EXPECT_NEAR(cells[0].y(), -0.75f, 0.051f);
  EXPECT_GE(map.occupiedVoxels().size(), 10u);
}

TEST(ObstacleMap, OfficeSceneWithMid360Pattern) {
  std::string source;
  const auto pattern = defaultMid360Pattern(&source);
  ASSERT_GT(pattern.size(), 20000u) << source;
  CloudFilter filter{FilterParams{}};
  ObstacleMap map{MapParams{}};
  const Scene scene = Scene::office();
  Eigen::Isometry3f T = Eigen::Isometry3f::Identity();
  T.translation() = kSensor;
  for (int s = 0; s < 5; ++s) {
    Cloud raw = simulateScan(scene, pattern, s * 20000, 20000, kSensor);
    EXPECT_GT(raw.size(), 19000u);
    Cloud obst, clear;
    const FilterStats fs = filter.apply(raw, T, obst, &clear);
    EXPECT_EQ(fs.non_finite, 0u);
    EXPECT_GT(fs.ground + fs.ceiling, 1000u);
    map.update(obst, &clear, kSensor, Eigen::Vector2f::Zero());
  }
  EXPECT_GT(cellsNear(map, 1.8f, -1.0f, 0.45f), 2u) << "person, pattern: " << source;
  EXPECT_GT(cellsNear(map, -2.0f, 2.0f, 0.45f), 2u) << "pillar";
  EXPECT_GT(cellsNear(map, 2.6f, 1.9f, 0.8f), 2u) << "desk";
  EXPECT_EQ(cellsNear(map, 0.f, 0.f, 0.9f), 0u) << "nothing around the robot";
}

TEST(ObstacleMap, SameResultAsOctomapInsertPointCloud) {
  // With a z band holding the whole room and no clearing rays, ObstacleMap's insertion (dense dedup grid +
  // clamped-free cache) must give exactly OctoMap's discretised insertPointCloud (same log-odds everywhere).
  MapParams mp;
  mp.max_ray_range = 6.0;
  mp.map_radius = 50.0;
  mp.prune_every = 1000;
  mp.min_obstacle_z = -1.0;
  mp.max_obstacle_z = 3.0;
  ObstacleMap map(mp);
  octomap::OcTree ref(mp.resolution);
  ref.setProbHit(mp.prob_hit);
  ref.setProbMiss(mp.prob_miss);
  ref.setClampingThresMin(mp.clamp_min);
  ref.setClampingThresMax(mp.clamp_max);
  ref.setOccupancyThres(mp.occupancy_threshold);
  const auto pattern = generatedMid360Pattern(100000);
  Scene scene = Scene::office();
  for (int s = 0; s < 8; ++s) {
    scene.cylinders.back().x = 1.8f - 0.2f * s;  // the person walks
    const Eigen::Vector3f origin(0.3f * s - 1.0f, 0.2f, 0.55f);
    Cloud raw = simulateScan(scene, pattern, s * 6000, 6000, origin);
    octomap::Pointcloud pc;
    Cloud world;
    for (const auto& p : raw.points) {
      pc.push_back(p.x + origin.x(), p.y + origin.y(), p.z + origin.z());
      world.push_back(pcl::PointXYZ(p.x + origin.x(), p.y + origin.y(), p.z + origin.z()));
    }
    ref.insertPointCloud(pc, octomap::point3d(origin.x(), origin.y(), origin.z()), mp.max_ray_range, false, true);
    const UpdateStats st = map.update(world, nullptr, origin, origin.head<2>());
    if (s > 5) EXPECT_GT(st.free_cells_cached, 0u) << "the cache should skip clamped cells";
  }
  std::size_t compared = 0, differ = 0;
  auto compare = [&](const octomap::OcTree& a, const octomap::OcTree& b) {
    for (auto it = a.begin_leafs(); it != a.end_leafs(); ++it) {
      const octomap::OcTreeNode* n = b.search(it.getCoordinate());
      ++compared;
      if (n == nullptr || std::abs(n->getLogOdds() - it->getLogOdds()) > 1e-4f) {
        if (++differ < 6)
          ADD_FAILURE() << "leaf " << it.getCoordinate() << " size " << it.getSize() << ": " << it->getLogOdds()
                        << " vs " << (n ? n->getLogOdds() : -999.f);
      }
    }
  };
  compare(ref, map.tree());
  compare(map.tree(), ref);
  EXPECT_GT(compared, 10000u);
  EXPECT_EQ(differ, 0u) << "of " << compared << " leaves";
}

TEST(ObstacleMap, RejectsBadParameters) {
  MapParams p;
  p.prob_hit = 0.4;
  EXPECT_THROW(ObstacleMap{p}, std::invalid_argument);
  p = MapParams{};
  p.resolution = 0.0;
  EXPECT_THROW(ObstacleMap{p}, std::invalid_argument);
  p = MapParams{};
  p.clamp_max = 0.4;
  EXPECT_THROW(ObstacleMap{p}, std::invalid_argument);
}

TEST(SyntheticScan, NpyReaderRejectsGarbage) {
  EXPECT_THROW(loadNpyPattern("/nonexistent/mid360.npy"), std::runtime_error);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}

namespace {
Cloud columnAt(float x, float y, float z0, float z1) {
  Cloud c;
  for (float z = z0; z <= z1 + 1e-3f; z += 0.1f) c.points.emplace_back(x, y, z);
  return c;
}
}  // namespace

TEST(ObstacleMap, VoxelsHitNearAPersonDecayWhenNoLongerHitFurnitureStays) {
  MapParams mp;
  mp.people_radius = 0.4;
  mp.dynamic_decay_time = 1.0;
  ObstacleMap map(mp);
  const Eigen::Vector3f origin(0.f, 0.f, 0.55f);
  const std::vector<Eigen::Vector2f> person{Eigen::Vector2f(2.f, 0.f)};
  Cloud hits = columnAt(2.05f, 0.05f, 0.15f, 1.65f);       // the person's legs to head
  const Cloud box = columnAt(3.05f, 1.05f, 0.15f, 0.35f);  // a low box, not near anybody
  hits.points.insert(hits.points.end(), box.points.begin(), box.points.end());
  for (int i = 0; i < 3; ++i) map.update(hits, nullptr, origin, Eigen::Vector2f::Zero(), 0.1 * i, &person);
  ASSERT_GT(cellsNear(map, 2.05f, 0.05f, 0.1f), 0u);
  ASSERT_GT(cellsNear(map, 3.05f, 1.05f, 0.1f), 0u);
  EXPECT_GE(map.numDynamic(), 10u);
  // The person walks off; no ray passes their old place again (the robot's blind zone): nothing hits, nothing
  // clears. Within the decay time the voxels stay, after it they are free; the box stays.
  const Cloud none;
  map.update(none, nullptr, origin, Eigen::Vector2f::Zero(), 1.0, nullptr);
  EXPECT_GT(cellsNear(map, 2.05f, 0.05f, 0.1f), 0u) << "0.8 s after the last hit: still there";
  const UpdateStats st = map.update(none, nullptr, origin, Eigen::Vector2f::Zero(), 1.3, nullptr);
  EXPECT_GE(st.decayed, 10u);
  EXPECT_EQ(cellsNear(map, 2.05f, 0.05f, 0.1f), 0u) << "1.1 s after the last hit: decayed";
  EXPECT_GT(cellsNear(map, 3.05f, 1.05f, 0.1f), 0u) << "furniture never decays";
  EXPECT_EQ(map.numDynamic(), 0u);
  for (int i = 0; i < 10; ++i) map.update(none, nullptr, origin, Eigen::Vector2f::Zero(), 2.0 + i, nullptr);
  EXPECT_GT(cellsNear(map, 3.05f, 1.05f, 0.1f), 0u);
}

TEST(ObstacleMap, AVoxelHitWhereNobodyIsBecomesStaticAgain) {
  MapParams mp;
  mp.people_radius = 0.4;
  ObstacleMap map(mp);
  const Eigen::Vector3f origin(0.f, 0.f, 0.55f);
  const std::vector<Eigen::Vector2f> person{Eigen::Vector2f(2.f, 0.f)};
  const Cloud pillar = columnAt(2.25f, 0.05f, 0.15f, 1.05f);  // a pillar the person stood next to
  for (int i = 0; i < 3; ++i) map.update(pillar, nullptr, origin, Eigen::Vector2f::Zero(), 0.1 * i, &person);
  EXPECT_GT(map.numDynamic(), 0u);
  map.update(pillar, nullptr, origin, Eigen::Vector2f::Zero(), 0.5, nullptr);  // the person has gone
  EXPECT_EQ(map.numDynamic(), 0u);
  const Cloud none;
  for (int i = 0; i < 5; ++i) map.update(none, nullptr, origin, Eigen::Vector2f::Zero(), 1.0 + i, nullptr);
  EXPECT_GT(cellsNear(map, 2.25f, 0.05f, 0.1f), 0u);
}

TEST(ObstacleMap, NoDecayWithoutPeopleRadiusOrStamp) {
  const Eigen::Vector3f origin(0.f, 0.f, 0.55f);
  const std::vector<Eigen::Vector2f> person{Eigen::Vector2f(2.f, 0.f)};
  const Cloud legs = columnAt(2.05f, 0.05f, 0.15f, 0.45f), none;
  for (double radius : {0.0, 0.4}) {
    MapParams mp;
    mp.people_radius = radius;
    ObstacleMap map(mp);
    const double t0 = radius > 0 ? std::numeric_limits<double>::quiet_NaN() : 0.0;
    for (int i = 0; i < 3; ++i) map.update(legs, nullptr, origin, Eigen::Vector2f::Zero(), t0, &person);
    for (int i = 0; i < 5; ++i) map.update(none, nullptr, origin, Eigen::Vector2f::Zero(), radius > 0 ? t0 : 2.0 + i, nullptr);
    EXPECT_GT(cellsNear(map, 2.05f, 0.05f, 0.1f), 0u) << "radius " << radius;
  }
  MapParams bad;
  bad.people_radius = -0.1;
  EXPECT_THROW(ObstacleMap{bad}, std::invalid_argument);
  bad.people_radius = 0.4;
  bad.dynamic_decay_time = 0.0;
  EXPECT_THROW(ObstacleMap{bad}, std::invalid_argument);
}

TEST(ObstacleMap, WithoutPublishDynamicPeopleAreLeftOutOfTheObstacles) {
  const Eigen::Vector3f origin(0.f, 0.f, 0.55f);
  const std::vector<Eigen::Vector2f> person{Eigen::Vector2f(2.f, 0.f)};
  Cloud hits = columnAt(2.05f, 0.05f, 0.15f, 1.65f);
  const Cloud box = columnAt(3.05f, 1.05f, 0.15f, 0.35f);
  hits.points.insert(hits.points.end(), box.points.begin(), box.points.end());
  for (bool publish : {true, false}) {
    MapParams mp;
    mp.people_radius = 0.4;
    mp.publish_dynamic = publish;
    ObstacleMap map(mp);
    for (int i = 0; i < 3; ++i) map.update(hits, nullptr, origin, Eigen::Vector2f::Zero(), 0.1 * i, &person);
    EXPECT_GE(map.numDynamic(), 10u);
    EXPECT_EQ(cellsNear(map, 2.05f, 0.05f, 0.1f) > 0u, publish) << "publish_dynamic " << publish;
    EXPECT_GT(cellsNear(map, 3.05f, 1.05f, 0.1f), 0u) << "furniture is always published";
    EXPECT_GT(map.occupiedVoxels().size(), 10u);  // the map itself (and its markers) keeps the person
    // the person left: once the voxel is hit where nobody is it is static again and published either way
    for (int i = 0; i < 3; ++i) map.update(hits, nullptr, origin, Eigen::Vector2f::Zero(), 0.5 + 0.1 * i, nullptr);
    EXPECT_GT(cellsNear(map, 2.05f, 0.05f, 0.1f), 0u);
  }
}
