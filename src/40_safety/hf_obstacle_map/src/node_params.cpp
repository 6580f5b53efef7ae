#include "hf_obstacle_map/node_params.h"

#include <stdexcept>

namespace hf_obstacle_map {

using hf_param_check::Range;

namespace {

void declareFilter(hf_param_check::Declarations<NodeParams>& d) {
  d.add("footprint_radius", &NodeParams::filter, &FilterParams::footprint_radius, 0.30, Range::nonNegative(),
        "m, robot footprint radius (robot.yaml)");
  d.add("body_margin", &NodeParams::filter, &FilterParams::body_margin, 0.10, Range::nonNegative(),
        "m added to the radius and height of the body crop cylinder");
  d.add("body_height", &NodeParams::filter, &FilterParams::body_height, 1.10, Range::nonNegative(), "m, robot height (robot.yaml)");
  d.add("ground_z", &NodeParams::filter, &FilterParams::ground_z, 0.08, Range::any(),
        "m in base_link; lower points are ground (clearing rays only)");
  d.add("ceiling_z", &NodeParams::filter, &FilterParams::ceiling_z, 1.80, Range::any(),
        "m in base_link; higher points are ceiling (clearing rays only), > ground_z");
  d.add("min_range", &NodeParams::filter, &FilterParams::min_range, 0.10, Range::nonNegative(), "m from the sensor; closer returns dropped");
  d.add("max_range", &NodeParams::filter, &FilterParams::max_range, 40.0, Range::positive(),
        "m from the sensor; farther returns dropped, > min_range");
  d.add("voxel_leaf", &NodeParams::filter, &FilterParams::voxel_leaf, 0.05, Range::offOrClosed(0.005, 10.0),
        "m, VoxelGrid leaf of obstacle points (0 = off; below 5 mm the PCL voxel index overflows)");
  d.add("clearing_voxel_leaf", &NodeParams::filter, &FilterParams::clearing_voxel_leaf, 0.20, Range::offOrClosed(0.005, 10.0),
        "m, VoxelGrid leaf of ground/ceiling points (0 = off)");
}

void declareMap(hf_param_check::Declarations<NodeParams>& d) {
  d.add("resolution", &NodeParams::map, &MapParams::resolution, 0.10, Range::closed(0.01, 1.0),
        "m, OctoMap leaf size (also the 2D cell size)");
  d.add("max_ray_range", &NodeParams::map, &MapParams::max_ray_range, 8.0, Range::positive(),
        "m, rays truncated here (free only, no obstacle beyond), > resolution");
  d.add("map_radius", &NodeParams::map, &MapParams::map_radius, 8.0, Range::positive(),
        "m, rolling window radius (xy) around the robot, > resolution");
  d.add("prune_every", &NodeParams::map, &MapParams::prune_every, 50, Range::atLeast(1),
        "rebuild the rolling window every N accepted clouds");
  d.add("prob_hit", &NodeParams::map, &MapParams::prob_hit, 0.70, Range::open(0.5, 1.0), "OctoMap hit probability");
  d.add("prob_miss", &NodeParams::map, &MapParams::prob_miss, 0.35, Range::open(0.0, 0.5), "OctoMap miss probability");
  d.add("clamp_min", &NodeParams::map, &MapParams::clamp_min, 0.12, Range::open(0.0, 1.0),
        "OctoMap lower clamping probability, < occupancy_threshold");
  d.add("clamp_max", &NodeParams::map, &MapParams::clamp_max, 0.90, Range::open(0.0, 1.0),
        "OctoMap upper clamping probability (low: fast clearing), > occupancy_threshold");
  d.add("occupancy_threshold", &NodeParams::map, &MapParams::occupancy_threshold, 0.50, Range::open(0.0, 1.0),
        "probability above which a voxel is an obstacle");
  d.add("people_radius", &NodeParams::map, &MapParams::people_radius, 0.45, Range::nonNegative(),
        "m (xy) around a detected person's position: voxels hit there decay when no longer hit (0 = off; "
        "core default 0)");
  d.add("dynamic_decay_time", &NodeParams::map, &MapParams::dynamic_decay_time, 1.0, Range::positive(),
        "s a voxel hit near a person stays after its last hit");
  d.add("publish_dynamic", &NodeParams::map, &MapParams::publish_dynamic, true,
        "false: voxels hit near a detected person are left out of `obstacles/points` (the planner sees people in "
        "the live scan; the map's copy trails them); the bringup keeps true (see \"People decay\")");
}

}  // namespace

const hf_param_check::Declarations<NodeParams>& nodeDeclarations() {
  static const hf_param_check::Declarations<NodeParams> table = [] {
    hf_param_check::Declarations<NodeParams> d("hf_obstacle_map");
    d.add("odom_frame", &NodeParams::odom_frame, "odom", "map frame of the octree and of `obstacles/points`");
    d.add("base_frame", &NodeParams::base_frame, "base_link", "robot frame for the body crop and height bands");
    declareFilter(d);
    declareMap(d);
    d.add("clear_with_filtered_rays", &NodeParams::clear_with_filtered_rays, true,
          "ray-cast free space to ground/ceiling hits");
    d.add("people_max_age", &NodeParams::people_max_age, 0.5, Range::positive(),
          "s between a persons frame and the cloud it is used with");
    d.add("max_cloud_age", &NodeParams::max_cloud_age, 0.5, Range::positive(),
          "s; older clouds (vs ROS time) are rejected");
    d.add("tf_timeout", &NodeParams::tf_timeout, 0.1, Range::nonNegative(),
          "s to wait for the transforms at the cloud stamp");
    d.add("marker_rate", &NodeParams::marker_rate, 2.0, Range::nonNegative(),
          "Hz of `obstacles/markers` (0 = off; only when subscribed)");
    d.add("expected_cloud_rate", &NodeParams::expected_cloud_rate, 10.0, Range::nonNegative(),
          "Hz the lidar publishes (robot.yaml `sensors/lidar/rate`); below 75 % of it over 2 s the diagnostics "
          "warn with the measured rate (0 = not checked)");
    d.check([](const NodeParams& p) {
      if (p.odom_frame.empty() || p.base_frame.empty()) return std::string("odom_frame/base_frame empty");
      try {  // the cores' cross-field rules (ground_z < ceiling_z, clamp_min < threshold < clamp_max, ...)
        p.filter.validate();
        withDerivedBands(p).map.validate();
      } catch (const std::invalid_argument& e) {
        return std::string(e.what());
      }
      return std::string();
    });
    return d;
  }();
  return table;
}

NodeParams withDerivedBands(NodeParams p) {
  p.map.min_obstacle_z = p.filter.ground_z - p.map.resolution;
  p.map.max_obstacle_z = p.filter.ceiling_z + p.map.resolution;
  return p;
}

}  // namespace hf_obstacle_map
