// gtests for CloudFilter: NaN/inf, range gate, body crop, ground/ceiling split, voxel grid, bad parameters.
#include <gtest/gtest.h>

#include <cstdlib>
#include <set>

#include <cmath>
#include <limits>

#include "hf_obstacle_map/cloud_filter.h"

using namespace hf_obstacle_map;

namespace {
Eigen::Isometry3f lidarPose(float z = 0.55f) {
  Eigen::Isometry3f T = Eigen::Isometry3f::Identity();
  T.translation() = Eigen::Vector3f(0.f, 0.f, z);
  return T;
}
Cloud cloudOf(std::initializer_list<pcl::PointXYZ> pts) {
  Cloud c;
  for (const auto& p : pts) c.push_back(p);
  c.is_dense = false;
  return c;
}
FilterParams noVoxel() {
  FilterParams p;
  p.voxel_leaf = 0.0;
  p.clearing_voxel_leaf = 0.0;
  return p;
}
}  // namespace

TEST(CloudFilter, DropsNanAndInfEvenWhenCloudClaimsDense) {
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  Cloud c = cloudOf({{nan, 1.f, 0.f}, {2.f, inf, 0.f}, {2.f, 0.f, -inf}, {2.f, 0.f, 0.f}});
  c.is_dense = true;  // a lying driver must not let NaN through
  CloudFilter f(noVoxel());
  Cloud obst, clear;
  const FilterStats st = f.apply(c, lidarPose(), obst, &clear);
  EXPECT_EQ(st.input, 4u);
  EXPECT_EQ(st.non_finite, 3u);
  ASSERT_EQ(obst.size(), 1u);
  for (const auto& p : obst.points) EXPECT_TRUE(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z));
}

TEST(CloudFilter, TransformsToBaseLinkAndKeepsObstacleBand) {
  // Lidar 0.55 m up: a point at sensor z = 0 is 0.55 m above the floor in base_link.
  CloudFilter f(noVoxel());
  Cloud obst, clear;
  f.apply(cloudOf({{2.f, 1.f, 0.f}}), lidarPose(), obst, &clear);
  ASSERT_EQ(obst.size(), 1u);
  EXPECT_NEAR(obst[0].x, 2.f, 1e-6);
  EXPECT_NEAR(obst[0].y, 1.f, 1e-6);
  EXPECT_NEAR(obst[0].z, 0.55f, 1e-6);
  // A rotated sensor (yaw 90 deg): sensor +x is base +y.
  Eigen::Isometry3f T = lidarPose();
  T.linear() = Eigen::AngleAxisf(static_cast<float>(M_PI / 2), Eigen::Vector3f::UnitZ()).toRotationMatrix();
  f.apply(cloudOf({{2.f, 0.f, 0.f}}), T, obst, &clear);
  ASSERT_EQ(obst.size(), 1u);
  EXPECT_NEAR(obst[0].x, 0.f, 1e-5);
  EXPECT_NEAR(obst[0].y, 2.f, 1e-5);
}

TEST(CloudFilter, CropsRobotBody) {
  FilterParams p = noVoxel();  // body cylinder: r = 0.30 + 0.10, height 1.10 + 0.10
  CloudFilter f(p);
  Cloud obst, clear;
  // In sensor coordinates (lidar at z = 0.55): bumper at 0.25 m (inside), arm at 0.35 m (inside the margin),
  // a leg at 0.45 m (outside), a point above the body (base z 1.5 m) inside the radius (kept).
  const FilterStats st = f.apply(cloudOf({{0.25f, 0.f, -0.3f}, {0.f, -0.35f, 0.2f}, {0.45f, 0.f, -0.3f},
                                          {0.1f, 0.1f, 0.95f}}),
                                 lidarPose(), obst, &clear);
  EXPECT_EQ(st.body, 2u);
  ASSERT_EQ(obst.size(), 2u);
  EXPECT_NEAR(obst[0].x, 0.45f, 1e-6);
  EXPECT_NEAR(obst[1].z, 1.5f, 1e-6);
}

TEST(CloudFilter, SplitsGroundAndCeilingIntoClearingRays) {
  CloudFilter f(noVoxel());  // ground_z 0.08, ceiling_z 1.8
  Cloud obst, clear;
  const FilterStats st = f.apply(cloudOf({{4.5f, 0.f, -0.55f},   // floor (z = 0)
                                          {4.5f, 0.f, -0.50f},   // z = 0.05: still ground
                                          {4.5f, 0.f, -0.40f},   // z = 0.15: obstacle (a low box)
                                          {1.5f, 0.f, 2.0f},     // z = 2.55: ceiling
                                          {1.5f, 0.f, 1.0f}}),   // z = 1.55: obstacle (a head)
                                 lidarPose(), obst, &clear);
  EXPECT_EQ(st.ground, 2u);
  EXPECT_EQ(st.ceiling, 1u);
  EXPECT_EQ(obst.size(), 2u);
  EXPECT_EQ(clear.size(), 3u);
  for (const auto& p : obst.points) EXPECT_TRUE(p.z >= 0.08f && p.z <= 1.8f);
  for (const auto& p : clear.points) EXPECT_TRUE(p.z < 0.08f || p.z > 1.8f);
  // Without a clearing cloud the filter still works.
  EXPECT_NO_THROW(f.apply(cloudOf({{4.5f, 0.f, -0.55f}}), lidarPose(), obst, nullptr));
}

TEST(CloudFilter, RangeGate) {
  FilterParams p = noVoxel();
  p.max_range = 10.0;
  CloudFilter f(p);
  Cloud obst;
  const FilterStats st = f.apply(cloudOf({{0.05f, 0.f, 0.f}, {12.f, 0.f, 0.f}, {5.f, 0.f, 0.f}}), lidarPose(), obst, nullptr);
  EXPECT_EQ(st.out_of_range, 2u);
  EXPECT_EQ(obst.size(), 1u);
}

TEST(CloudFilter, VoxelGridMergesDuplicates) {
  FilterParams p;
  p.voxel_leaf = 0.1;
  CloudFilter f(p);
  Cloud in;
  for (int i = 0; i < 100; ++i) in.push_back(pcl::PointXYZ(2.01f + 0.0005f * i, 1.01f, 0.01f));  // one voxel
  for (int i = 0; i < 100; ++i) in.push_back(pcl::PointXYZ(3.01f, 1.01f + 0.0005f * i, 0.01f));  // another
  Cloud obst;
  const FilterStats st = f.apply(in, lidarPose(), obst, nullptr);
  EXPECT_EQ(st.obstacles, 2u);
  EXPECT_EQ(obst.size(), 2u);
}

TEST(CloudFilter, EmptyCloud) {
  CloudFilter f(FilterParams{});
  Cloud empty, obst, clear;
  const FilterStats st = f.apply(empty, lidarPose(), obst, &clear);
  EXPECT_EQ(st.input, 0u);
  EXPECT_TRUE(obst.empty());
  EXPECT_TRUE(clear.empty());
}

TEST(CloudFilter, RejectsBadParameters) {
  FilterParams p;
  p.ground_z = 2.0;  // above the ceiling
  EXPECT_THROW(CloudFilter{p}, std::invalid_argument);
  p = FilterParams{};
  p.voxel_leaf = std::nan("");
  EXPECT_THROW(CloudFilter{p}, std::invalid_argument);
  p = FilterParams{};
  p.footprint_radius = -1;
  EXPECT_THROW(CloudFilter{p}, std::invalid_argument);
}

TEST(CloudFilter, PlannerRawScanCells) {
  // hf_local_planner's raw-scan obstacles: finite points, z band in base_link, a 2D body crop (no height
  // limit), a horizontal range, then distinct floor cells in odom. CloudFilter + floorCells give the same
  // cells as that loop written out.
  FilterParams fp;
  fp.footprint_radius = 0.30;
  fp.body_margin = 0.05;
  fp.body_height = 100.0;  // the crop has no height limit
  fp.ground_z = 0.05;
  fp.ceiling_z = 1.6;
  fp.min_range = 0.0;
  fp.max_range = 1e3;
  fp.voxel_leaf = 0.0;
  fp.max_xy_range = 6.0;
  const CloudFilter filter(fp);
  Eigen::Isometry3f base_T_sensor = Eigen::Isometry3f::Identity();
  base_T_sensor.translation() = Eigen::Vector3f(0.1f, 0.f, 0.55f);
  Eigen::Isometry3d odom_T_base = Eigen::Isometry3d::Identity();
  odom_T_base.translation() = Eigen::Vector3d(1.3, -2.1, 0.0);
  odom_T_base.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  Cloud in;
  std::srand(3);
  for (int i = 0; i < 5000; ++i) {
    auto u = [] { return static_cast<float>(std::rand()) / RAND_MAX; };
    in.push_back(pcl::PointXYZ(16 * u() - 8, 16 * u() - 8, 2.5f * u() - 0.6f));
  }
  in.push_back(pcl::PointXYZ(NAN, 0, 0));
  Cloud obst;
  filter.apply(in, base_T_sensor, obst, nullptr);
  const auto cells = floorCells(obst, odom_T_base, 0.05);
  std::set<std::pair<double, double>> expected;
  for (const auto& p : in.points) {
    if (!std::isfinite(p.x)) continue;
    const Eigen::Vector3d b = base_T_sensor.cast<double>() * Eigen::Vector3d(p.x, p.y, p.z);
    if (b.z() < 0.05 || b.z() > 1.6) continue;
    const double r = std::hypot(b.x(), b.y());
    if (r < 0.35 || r > 6.0) continue;
    const Eigen::Vector3d o = odom_T_base * b;
    expected.insert({(std::floor(o.x() / 0.05) + 0.5) * 0.05, (std::floor(o.y() / 0.05) + 0.5) * 0.05});
  }
  std::set<std::pair<double, double>> got;
  for (const auto& c : cells) got.insert({c.x(), c.y()});
  EXPECT_EQ(got.size(), cells.size());  // distinct
  EXPECT_GT(expected.size(), 1000u);
  std::size_t common = 0;
  for (const auto& c : got) common += expected.count(c);
  // float vs double at a cell border may move a point by one cell: allow a handful out of thousands
  EXPECT_GE(common + 5, expected.size());
  EXPECT_GE(common + 5, got.size());
  EXPECT_THROW(floorCells(obst, odom_T_base, 0.0), std::invalid_argument);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
