// local_planner_node's own parameters (ROS-free declarations, beside the planner's plannerDeclarations()).
#pragma once

#include <string>

#include <hf_param_check/declarations.h>

namespace hf_local_planner {

struct NodeParams {
  std::string odom_frame = "odom";
  std::string base_frame = "base_link";
  double tf_timeout = 0.0;          // s, waiting for a transform of a goal / cloud (0 = what tf has now)
  int max_marker_rollouts = 60;     // rollouts drawn on local_planner/trajectories
  double diagnostics_period = 1.0;  // s
  // The latest raw lidar scan (lidar/points), filtered by hf_obstacle_map's CloudFilter, is added to the
  // obstacle map's points for the planner and its e-stop: the rolling OctoMap needs several hits before a
  // cell that was seen free becomes occupied, so a person walking toward the robot was often missing from
  // obstacles/points (and the map's body crop hides everything within 0.1 m of the footprint).
  bool lidar_obstacles = true;
  double lidar_min_z = 0.08;        // m in base_link: lower points are the floor
  double lidar_max_z = 1.80;        // m in base_link: higher points are ceiling / overhead
  double lidar_max_range = 4.0;     // m from the sensor: farther points are left to the map
  double lidar_body_margin = 0.0;   // m: points within footprint_radius + this (and the robot's height) are the robot
  double lidar_body_height = 1.10;  // m, robot height (robot.yaml robot/height)
  double lidar_cell = 0.05;         // m: the scan is reduced to one point per cell of this grid (odom)
  // Input rates (diagnostics warn below 75 % over 2 s; 0 = not checked): a lidar at half rate or a starved
  // odometry driver still looks fresh to the staleness checks.
  double expected_cloud_rate = 10.0;  // Hz of obstacles/points and lidar/points (robot.yaml sensors/lidar/rate)
  double expected_odom_rate = 0.0;    // Hz of odom
};

const hf_param_check::Declarations<NodeParams>& nodeDeclarations();

}  // namespace hf_local_planner
