// ROS-free lidar point filter: drop NaN/inf and out-of-range returns, transform to base_link, crop the
// robot's own body, split off ground and ceiling hits (kept apart as free-space "clearing" rays), voxel grid.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

namespace hf_obstacle_map {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;

struct FilterParams {
  double footprint_radius = 0.30;  // m, robot footprint (circle) from robot.yaml
  double body_margin = 0.10;       // m, added to the radius and the height of the body cylinder
  double body_height = 1.10;       // m, robot height from robot.yaml
  double ground_z = 0.08;          // m in base_link: points below are ground
  double ceiling_z = 1.80;         // m in base_link: points above are ceiling / overhead
  double min_range = 0.10;         // m from the sensor: closer returns are dropped (sensor blind zone)
  double max_range = 40.0;         // m from the sensor: farther returns are dropped
  double voxel_leaf = 0.05;        // m, VoxelGrid leaf for obstacle points (0 = off)
  double clearing_voxel_leaf = 0.20;  // m, VoxelGrid leaf for ground/ceiling (clearing) points (0 = off)
  double max_xy_range = 0.0;       // m in base_link xy from the robot's centre: farther points are dropped
                                   // (0 = off; the planner's raw-scan obstacles use it)
  // Throws std::invalid_argument with a message naming the offending field.
  void validate() const;
};

struct FilterStats {
  std::size_t input = 0;         // points in the cloud
  std::size_t non_finite = 0;    // NaN / inf coordinates
  std::size_t out_of_range = 0;  // closer than min_range or farther than max_range (or max_xy_range)
  std::size_t body = 0;          // inside the robot's body cylinder
  std::size_t ground = 0;        // below ground_z (kept as clearing rays)
  std::size_t ceiling = 0;       // above ceiling_z (kept as clearing rays)
  std::size_t obstacles = 0;     // obstacle points after the voxel grid
  std::size_t clearing = 0;      // clearing points after the voxel grid
  std::string summary() const;
};

// The distinct `cell`-sized floor cells (centres, map frame) of base_link points mapped by map_T_base: the
// planner's 2D obstacle points from a filtered scan. Computed in double, as tf2 would.
std::vector<Eigen::Vector2d> floorCells(const Cloud& base_points, const Eigen::Isometry3d& map_T_base, double cell);

class CloudFilter {
 public:
  explicit CloudFilter(const FilterParams& params);
  const FilterParams& params() const { return params_; }

  // `in` is in the sensor frame; base_T_sensor maps sensor coordinates to base_link. Output clouds are in
  // base_link. `clearing` (ground and ceiling hits) may be null when the caller does not need it.
  FilterStats apply(const Cloud& in, const Eigen::Isometry3f& base_T_sensor, Cloud& obstacles,
                    Cloud* clearing) const;

 private:
  void voxelize(Cloud& cloud, double leaf_size) const;
  FilterParams params_;
};

}  // namespace hf_obstacle_map
