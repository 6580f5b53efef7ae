// The ROS side of the planner core (library hf_local_planner_ros, grid_map_ros style): strict parameter
// loading (robot.yaml's tree included), PointCloud2 -> odom xy, and the node's output messages.
#pragma once

#include <map>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <diagnostic_msgs/DiagnosticStatus.h>
#include <hf_msgs/PlannerStatus.h>
#include <ros/node_handle.h>
#include <sensor_msgs/PointCloud2.h>
#include <visualization_msgs/MarkerArray.h>
#include <hf_obstacle_map/cloud_filter.h>
#include <hf_obstacle_map/people_frames.h>
#include <nav_msgs/Odometry.h>

#include "hf_local_planner/node_params.h"
#include "hf_local_planner/params.h"
#include "hf_local_planner/planner.h"
#include "hf_local_planner/types.h"

namespace hf_local_planner {

// The private sub-namespace of the dynamic_reconfigure server (~live): loadParams leaves it out.
constexpr const char* kLiveNamespace = "live";

// Every private parameter, strictly. robot.yaml's tree (robot/..., sensors/...) may be loaded into the
// private namespace: robot/limits/* and robot/footprint_radius feed the planner, robot/base_frame,
// robot/odom_frame, robot/height and sensors/lidar/rate (expected_cloud_rate) the node, the rest of robot.yaml
// is ignored. Throws ParamError.
void loadParams(const ros::NodeHandle& pnh, PlannerParams* planner, NodeParams* node);
// The same split of a flat map (tests): robot.yaml's keys as "robot/limits/max_v".
void splitParams(const ParamMap& values, const std::string& where, PlannerParams* planner, NodeParams* node);

// The robot state of an odometry message (stamp: now when it has none).
RobotState stateFromOdometry(const nav_msgs::Odometry& m, double now);
double yawOf(const geometry_msgs::Quaternion& q);
// "" or why the step from prev to next is an odometry jump: a pose step the reported speeds cannot explain
// (more than 0.25 m + dt * the larger speed; a wheel odometry reset, a driver's jump).
std::string odometryJump(const RobotState& prev, const RobotState& next);
// The people of every camera whose last frame is fresh (within obstacle_timeout) go to the planner with the
// oldest of those frames' stamps; fresh frames with nobody in them are news too (the tracks drop whoever left).
void setFreshPeople(const hf_obstacle_map::PeopleFrames& frames, double now, Planner* planner);

// hf_obstacle_map's CloudFilter for the raw scan: the node's lidar_* parameters and the planner's footprint.
hf_obstacle_map::FilterParams lidarFilterParams(const PlannerParams& planner, const NodeParams& node);
// A live change of the parameters with its speed limits capped at the robot's (start-up) ones.
PlannerParams withinLimits(PlannerParams p, const Limits& hard);

// x, y of every point of `m` (float32 x, y[, z]) mapped by odom_T_cloud; *bad counts the non-finite ones.
void cloudToOdom(const sensor_msgs::PointCloud2& m, const Eigen::Isometry3d& odom_T_cloud, std::vector<Point2>* out,
                 size_t* bad);

// The points (base_link) mapped by odom_T_base, one per `cell` x `cell` cell of odom (its centre).
void pointsToOdomCells(const hf_obstacle_map::Cloud& base_points, const Eigen::Isometry3d& odom_T_base, double cell,
                       std::vector<Point2>* out);

hf_msgs::PlannerStatus statusMsg(const PlanOutput& o, const ros::Time& stamp, const std::string& frame);
// Up to max_rollouts sampled rollouts (green admissible, red not) and the chosen one (blue).
visualization_msgs::MarkerArray rolloutMarkers(const std::vector<Rollout>& rollouts, int chosen, int max_rollouts,
                                               const std::string& frame, const ros::Time& stamp);

// What the node counts for its diagnostics.
struct NodeCounters {
  size_t cycles = 0, estops = 0, clouds = 0, empty_clouds = 0, lidar_clouds = 0, lidar_points = 0, dropped = 0;
  size_t rejections = 0, reported_rejections = 0;  // every rejected input (malformed frames included)
  std::map<std::string, size_t> malformed;          // topic -> frames that did not deserialize
  std::string last_rejection;
};
// WARN (at least) while there are rejections not reported yet or `slow_inputs` (RateMonitor::problem lines);
// the message is the planner's reason, then the new rejections' count and the last one, then the slow inputs.
diagnostic_msgs::DiagnosticStatus diagnosticsMsg(const PlanStatus& last, const NodeCounters& c, const std::string& mode,
                                                 size_t obstacle_points, size_t people,
                                                 const std::vector<std::string>& slow_inputs = {});

}  // namespace hf_local_planner
