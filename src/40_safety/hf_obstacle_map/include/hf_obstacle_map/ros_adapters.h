// The ROS side of hf_obstacle_map's cores, shared by obstacle_map_node and hf_local_planner's node (library
// hf_obstacle_map_ros, in the style of grid_map_ros): PointCloud2 checks and conversion for CloudFilter,
// PersonArray -> map-frame xy for PeopleFrames, tf lookups with a bounded fallback.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <hf_msgs/PersonArray.h>
#include <ros/time.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_ros/buffer.h>
#include <visualization_msgs/MarkerArray.h>

#include "hf_obstacle_map/cloud_filter.h"

namespace hf_obstacle_map {

// Why `m` is not a usable xyz cloud ("" = usable): reason is a short key for counters ("bad fields",
// "malformed cloud", "empty cloud"), detail the explanation. need_z: the z field is required too.
struct CloudCheck {
  std::string reason, detail;
  bool ok() const { return reason.empty(); }
};
CloudCheck checkCloud(const sensor_msgs::PointCloud2& m, bool need_z = true);

// target <- source at `stamp`, waiting up to `timeout` s; when that fails and latest_slack > 0, the latest
// transform if its stamp is within latest_slack s of `stamp` (odometry not yet at a camera's stamp).
// Throws tf2::TransformException.
Eigen::Isometry3d lookupIsometry(const tf2_ros::Buffer& tf, const std::string& target, const std::string& source,
                                 const ros::Time& stamp, double timeout, double latest_slack = 0.0);

// The finite person positions of `m` (its frame).
std::vector<Eigen::Vector3d> personPositions(const hf_msgs::PersonArray& m);

// `m`'s people as xy in `map_frame` (through lookupIsometry at m's stamp; no lookup when nobody is finite).
// false with `error` set for a message without stamp or frame_id, or without a transform.
bool personsToMap(const hf_msgs::PersonArray& m, const tf2_ros::Buffer& tf, const std::string& map_frame,
                  double tf_timeout, double latest_slack, std::vector<Eigen::Vector2d>* out, std::string* error);

// Floor cells (map frame) as a PointCloud2 of x, y, z = 0.
sensor_msgs::PointCloud2 floorCellsMsg(const std::vector<Eigen::Vector2f>& cells, const std::string& frame,
                                       const ros::Time& stamp);

// Voxel centres as one CUBE_LIST marker (namespace `ns`), coloured by height from blue (z0) to red (z1).
visualization_msgs::MarkerArray voxelMarkers(const std::vector<Eigen::Vector3f>& voxels, double size, double z0,
                                             double z1, const std::string& ns, const std::string& frame,
                                             const ros::Time& stamp);

}  // namespace hf_obstacle_map
