// The parameters of obstacle_map_node, declared once (hf_param_check): type, default, range and doc of each
// key; the node loads its private namespace through them, the docs table (docs/hf_obstacle_map.md) is their
// dump (a gtest compares). ROS-free. Nothing here is offered through dynamic_reconfigure: each key either
// shapes the octree (a change means a new, empty map: the robot blind for seconds) or the height bands and
// body crop that the planner's clearance relies on.
#pragma once

#include <string>

#include <hf_param_check/declarations.h>

#include "hf_obstacle_map/cloud_filter.h"
#include "hf_obstacle_map/obstacle_map.h"

namespace hf_obstacle_map {

struct NodeParams {
  std::string odom_frame = "odom";
  std::string base_frame = "base_link";
  FilterParams filter;
  MapParams map;  // min/max_obstacle_z are derived from the filter's band (withDerivedBands)
  bool clear_with_filtered_rays = true;
  double max_cloud_age = 0.5;   // s
  double tf_timeout = 0.1;      // s
  double marker_rate = 2.0;     // Hz
  double people_max_age = 0.5;  // s
  double expected_cloud_rate = 10.0;  // Hz of lidar/points (robot.yaml sensors/lidar/rate); 0 = not checked
};

const hf_param_check::Declarations<NodeParams>& nodeDeclarations();

// The published z band is the filter's band (odom z = base_link z on a flat floor) padded by one voxel.
NodeParams withDerivedBands(NodeParams p);

}  // namespace hf_obstacle_map
