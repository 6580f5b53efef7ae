#include "hf_local_planner/node_params.h"

namespace hf_local_planner {

using hf_param_check::Range;

const hf_param_check::Declarations<NodeParams>& nodeDeclarations() {
  static const hf_param_check::Declarations<NodeParams> table = [] {
    const NodeParams k;
    hf_param_check::Declarations<NodeParams> d("local_planner");
    d.add("odom_frame", &NodeParams::odom_frame, k.odom_frame,
          "frame of odometry, goals and obstacles (robot.yaml `robot/odom_frame`)");
    d.add("base_frame", &NodeParams::base_frame, k.base_frame, "robot frame (robot.yaml `robot/base_frame`)");
    d.add("tf_timeout", &NodeParams::tf_timeout, k.tf_timeout, Range::closed(0.0, 0.05),
          "s to wait for a goal / cloud transform (0: what tf has now; never blocks the loop long)");
    d.add("max_marker_rollouts", &NodeParams::max_marker_rollouts, k.max_marker_rollouts, Range::atLeast(1),
          "rollouts drawn on `local_planner/trajectories`");
    d.add("diagnostics_period", &NodeParams::diagnostics_period, k.diagnostics_period, Range::positive(),
          "s between `diagnostics` messages");
    d.add("lidar_obstacles", &NodeParams::lidar_obstacles, k.lidar_obstacles,
          "also use the latest raw scan (`lidar/points`, filtered by hf_obstacle_map's CloudFilter) as obstacles "
          "for the planner and its e-stop, added to `obstacles/points` while it is fresher than `obstacle_timeout` "
          "(false = the map only)");
    d.add("lidar_min_z", &NodeParams::lidar_min_z, k.lidar_min_z, Range::closed(-10.0, 10.0),
          "m in `base_frame`: lower raw points are the floor (hf_obstacle_map `ground_z`)");
    d.add("lidar_max_z", &NodeParams::lidar_max_z, k.lidar_max_z, Range::closed(-10.0, 10.0),
          "m in `base_frame`: higher raw points are ceiling / overhead (hf_obstacle_map `ceiling_z`)");
    d.add("lidar_max_range", &NodeParams::lidar_max_range, k.lidar_max_range, Range::openClosed(0.0, 50.0),
          "m from the sensor: farther raw points are left to the map");
    d.add("lidar_body_margin", &NodeParams::lidar_body_margin, k.lidar_body_margin, Range::closed(0.0, 0.5),
          "m: raw points within `footprint_radius` + this (up to the robot's height + this) are the robot itself");
    d.add("lidar_body_height", &NodeParams::lidar_body_height, k.lidar_body_height, Range::positive(),
          "m, robot height for the body crop (robot.yaml `robot/height`)");
    d.add("lidar_cell", &NodeParams::lidar_cell, k.lidar_cell, Range::closed(0.01, 0.5),
          "m: the raw scan is reduced to one point (cell centre, `odom`) per cell of this grid");
    d.add("expected_cloud_rate", &NodeParams::expected_cloud_rate, k.expected_cloud_rate, Range::nonNegative(),
          "Hz of `obstacles/points` and `lidar/points` (robot.yaml `sensors/lidar/rate`); below 75 % of it over "
          "2 s the diagnostics warn with the measured rate (0 = not checked)");
    d.add("expected_odom_rate", &NodeParams::expected_odom_rate, k.expected_odom_rate, Range::nonNegative(),
          "Hz of `odom`; below 75 % of it over 2 s the diagnostics warn with the measured rate (0 = not checked)");
    d.check([](const NodeParams& p) -> std::string {
      if (p.odom_frame.empty() || p.base_frame.empty()) return "odom_frame/base_frame must not be empty";
      return p.lidar_min_z < p.lidar_max_z ? "" : "lidar_min_z must be below lidar_max_z";
    });
    return d;
  }();
  return table;
}

}  // namespace hf_local_planner
