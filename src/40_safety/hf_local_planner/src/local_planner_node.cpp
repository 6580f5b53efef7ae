// local_planner_node: wires ROS to the ROS-free Planner (odometry, obstacle clouds, the raw lidar scan through
// hf_obstacle_map's CloudFilter, detected people, requests in; cmd_vel, status, markers, diagnostics out).
// Every input is subscribed through hf_obstacle_map's Checked<M>: a frame that does not deserialize is counted
// per topic and reported; the rates of the clouds and of odometry are checked against the expected ones.
#include <cmath>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/Twist.h>
#include <hf_msgs/PersonArray.h>
#include <hf_msgs/PlannerStatus.h>
#include <hf_obstacle_map/checked_message.h>
#include <hf_obstacle_map/people_frames.h>
#include <hf_obstacle_map/rate_monitor.h>
#include <hf_obstacle_map/ros_adapters.h>
#include <hf_param_check/dynamic_params.h>
#include <nav_msgs/Odometry.h>
#include <pcl_conversions/pcl_conversions.h>
#include <ros/ros.h>
#include <std_msgs/UInt32.h>
#include <tf2_geometry_msgs/tf2_geometry_msgs.h>
#include <tf2_ros/transform_listener.h>

#include "hf_local_planner/LocalPlannerConfig.h"
#include "hf_local_planner/planner.h"
#include "hf_local_planner/ros_adapters.h"

namespace hf_local_planner {
namespace {

constexpr double kTfSlack = 0.1;  // s: a pose at most this far from a scan's / an image's stamp
using hf_obstacle_map::Checked;

class LocalPlannerNode {
 public:
  LocalPlannerNode(ros::NodeHandle& nh, ros::NodeHandle& pnh, const PlannerParams& pp, const NodeParams& np)
      : nh_(nh), np_(np), hard_(pp.limits), planner_(pp), filter_(lidarFilterParams(pp, np)), tf_listener_(tf_),
        cloud_rate_(np.expected_cloud_rate), lidar_rate_(np.expected_cloud_rate), odom_rate_(np.expected_odom_rate) {
    cmd_pub_ = nh_.advertise<geometry_msgs::Twist>("cmd_vel", 1);
    status_pub_ = nh_.advertise<hf_msgs::PlannerStatus>("local_planner/status", 1);
    interventions_pub_ = nh_.advertise<std_msgs::UInt32>("local_planner/interventions", 1);
    traj_pub_ = nh_.advertise<visualization_msgs::MarkerArray>("local_planner/trajectories", 1);
    diag_pub_ = nh_.advertise<diagnostic_msgs::DiagnosticArray>("diagnostics", 1);
    const auto nodelay = ros::TransportHints().tcpNoDelay();
    subscribe<nav_msgs::Odometry>("odom", 5, &LocalPlannerNode::odomCb, &odom_rate_, nodelay);
    subscribe<sensor_msgs::PointCloud2>("obstacles/points", 2, &LocalPlannerNode::cloudCb, &cloud_rate_);
    if (np_.lidar_obstacles)
      subscribe<sensor_msgs::PointCloud2>("lidar/points", 1, &LocalPlannerNode::lidarCb, &lidar_rate_, nodelay);
    subscribe<geometry_msgs::Twist>("following/cmd_request", 5, &LocalPlannerNode::cmdCb);
    subscribe<geometry_msgs::PoseStamped>("following/local_goal", 5, &LocalPlannerNode::goalCb);
    if (pp.nav_people_radius > 0 || pp.people_predict_decel > 0) {
      // one subscription per camera; people seen by both are merged by the planner's tracks
      const std::vector<std::string> topics{"perception/fisheye/persons", "perception/rgbd/persons"};
      people_ = hf_obstacle_map::PeopleFrames(topics.size());
      for (size_t k = 0; k < topics.size(); ++k)
        subscribe<hf_msgs::PersonArray>(topics[k], 2, [this, k](const hf_msgs::PersonArray& m) { personsCb(k, m); });
    }
    dyn_ = std::make_unique<hf_param_check::DynamicParams<PlannerParams, LocalPlannerConfig>>(
        plannerDeclarations(), ros::NodeHandle(pnh, kLiveNamespace), pp, [this](const PlannerParams& p) { pending_ = std::make_unique<PlannerParams>(p); },
        [this](const PlannerParams& p) { return withinLimits(p, hard_); });
    timer_ = nh_.createTimer(ros::Duration(pp.control_period), &LocalPlannerNode::cycle, this);
    diag_timer_ = nh_.createTimer(ros::Duration(np.diagnostics_period), &LocalPlannerNode::diagnostics, this);
    ROS_INFO("local_planner: mode=%s margin=%.2f m footprint=%.2f m period=%.3f s e-stop=%s raw lidar=%s",
             modeName(pp.mode).c_str(), pp.safety_margin, pp.footprint_radius, pp.control_period,
             pp.emergency_stop ? "on" : "OFF", np.lidar_obstacles ? "on" : "off");
  }

 private:
  // `topic` through Checked<M>: a frame that is not an M is counted and reported, never given to `use`;
  // every frame counts for the topic's rate (when `rate` is given).
  template <class M, class Use>
  void subscribe(const std::string& topic, uint32_t queue, Use use, hf_obstacle_map::RateMonitor* rate = nullptr,
                 const ros::TransportHints& hints = ros::TransportHints()) {
    const std::function<void(const M&)> f = [this, use](const M& m) { invoke(use, m); };
    const std::string name = nh_.resolveName(topic);
    subs_.push_back(nh_.subscribe<Checked<M>>(
        topic, queue,
        [this, name, f, rate](const typename Checked<M>::ConstPtr& m) {
          if (rate) rate->tick(ros::Time::now().toSec());
          if (!m->error.empty()) return malformed(name, hf_obstacle_map::malformedReason(name, *m));
          f(m->msg);
        },
        ros::VoidConstPtr(), hints));
    if (rate) rates_.emplace_back(name, rate);
  }
  template <class M>
  void invoke(void (LocalPlannerNode::*cb)(const M&), const M& m) { (this->*cb)(m); }
  template <class M, class F>
  void invoke(const F& cb, const M& m) { cb(m); }

  void malformed(const std::string& topic, const std::string& why) {
    ++counters_.malformed[topic];
    reject(why);
  }

  void odomCb(const nav_msgs::Odometry& m) {
    if (!m.header.frame_id.empty() && m.header.frame_id != np_.odom_frame)
      return reject("odometry in frame '" + m.header.frame_id + "', expected '" + np_.odom_frame + "'");
    const hf_local_planner::RobotState s = stateFromOdometry(m, ros::Time::now().toSec());
    // reported in diagnostics (WARN); the pose is used as it is, tf carries the same jump to the obstacles
    const std::string jump = have_odom_ ? odometryJump(state_, s) : "";
    if (!jump.empty()) reject(jump);
    state_ = s;  // non-finite values: the planner's e-stop
    have_odom_ = true;
  }

  void cloudCb(const sensor_msgs::PointCloud2& m) {
    const double now = ros::Time::now().toSec(), stamp = m.header.stamp.isZero() ? now : m.header.stamp.toSec();
    if (!usableStamp("obstacle cloud", stamp, last_cloud_stamp_, now)) return;
    if (!usableCloud("obstacle cloud", m, false)) return;
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    if (m.header.frame_id != np_.odom_frame && !lookup(np_.odom_frame, m, 0.0, &T)) return;
    cloudToOdom(m, T, &map_pts_, &counters_.dropped);
    last_cloud_stamp_ = stamp;
    have_map_ = true;
    counters_.empty_clouds += map_pts_.empty();
    ++counters_.clouds;
    commitObstacles(now);
  }

  // The raw scan through CloudFilter (floor, ceiling, the robot itself, far points dropped), then in odom with
  // one point per lidar_cell cell. Added to the map's points; it does not make stale map data fresh.
  void lidarCb(const sensor_msgs::PointCloud2& m) {
    const double now = ros::Time::now().toSec();
    if (m.header.stamp.isZero() || m.header.frame_id.empty()) return reject("lidar cloud without stamp or frame_id: ignored");
    if (!usableStamp("lidar cloud", m.header.stamp.toSec(), last_lidar_stamp_, now)) return;
    if (!usableCloud("lidar cloud", m, true)) return;
    Eigen::Isometry3d base_T_s, odom_T_base;
    if (!lookup(np_.base_frame, m, 0.0, &base_T_s)) return;
    try {
      odom_T_base = hf_obstacle_map::lookupIsometry(tf_, np_.odom_frame, np_.base_frame, m.header.stamp, np_.tf_timeout, kTfSlack);
    } catch (const tf2::TransformException& e) {
      return reject(std::string("lidar cloud: no odometry at its stamp: ") + e.what());
    }
    hf_obstacle_map::Cloud raw, kept;
    pcl::fromROSMsg(m, raw);
    filter_.apply(raw, base_T_s.cast<float>(), kept, nullptr);
    pointsToOdomCells(kept, odom_T_base, np_.lidar_cell, &lidar_pts_);
    last_lidar_stamp_ = m.header.stamp.toSec();
    ++counters_.lidar_clouds;
    commitObstacles(now);
  }

  // Detected people (torso centres) -> odom xy, per camera, for the navigation function and the people tracks.
  void personsCb(size_t k, const hf_msgs::PersonArray& m) {
    std::vector<Eigen::Vector2d> xy;
    std::string error;
    if (!hf_obstacle_map::personsToMap(m, tf_, np_.odom_frame, np_.tf_timeout, kTfSlack, &xy, &error))
      return reject("persons: " + error);
    people_.set(k, m.header.stamp.toSec(), std::move(xy));
  }

  // The planner (and its e-stop) get the map's points plus the latest raw scan while that is fresh. The stamp
  // is the map's: stale or missing map data stop the robot exactly as before.
  void commitObstacles(double now) {
    if (!have_map_) return;
    const bool lidar_fresh = np_.lidar_obstacles && now - last_lidar_stamp_ <= planner_.params().obstacle_timeout;
    pts_.assign(map_pts_.begin(), map_pts_.end());
    if (lidar_fresh) pts_.insert(pts_.end(), lidar_pts_.begin(), lidar_pts_.end());
    planner_.setObstacles(pts_, last_cloud_stamp_);
    counters_.lidar_points = lidar_fresh ? lidar_pts_.size() : 0;
  }

  void cmdCb(const geometry_msgs::Twist& m) {  // NaN, huge values: the planner rejects and brakes
    request_ = Request::velocity(m.linear.x, m.angular.z, ros::Time::now().toSec());
  }

  void goalCb(const geometry_msgs::PoseStamped& m) {
    const auto& p = m.pose.position;
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) return reject("local goal with non-finite position: rejected");
    if (m.header.frame_id.empty()) return reject("local goal without frame_id: rejected");
    geometry_msgs::PoseStamped g = m;
    try {
      if (m.header.frame_id != np_.odom_frame) g = tf_.transform(m, np_.odom_frame, ros::Duration(np_.tf_timeout));
    } catch (const tf2::TransformException& e) {
      return reject("local goal in frame '" + m.header.frame_id + "' cannot be transformed to '" + np_.odom_frame + "': " + e.what() + ": rejected");
    }
    request_ = Request::goal(g.pose.position.x, g.pose.position.y, ros::Time::now().toSec(), yawOf(g.pose.orientation));
  }

  bool lookup(const std::string& target, const sensor_msgs::PointCloud2& m, double slack, Eigen::Isometry3d* T) {
    try {
      *T = hf_obstacle_map::lookupIsometry(tf_, target, m.header.frame_id, m.header.stamp, np_.tf_timeout, slack);
      return true;
    } catch (const tf2::TransformException& e) {
      reject("cloud in frame '" + m.header.frame_id + "' cannot be transformed to '" + target + "': " + e.what());
      return false;
    }
  }

  // float32 x, y (and z) fields, consistent sizes; an empty cloud is free space
  bool usableCloud(const char* what, const sensor_msgs::PointCloud2& m, bool need_z) {
    const auto check = hf_obstacle_map::checkCloud(m, need_z);
    if (check.ok() || check.reason == "empty cloud") return true;
    reject(std::string(what) + ": " + check.detail + ": ignored");
    return false;
  }

  // A cloud older than the previous one (out of order) or than obstacle_timeout is rejected, with the reason.
  bool usableStamp(const char* what, double stamp, double last_stamp, double now) {
    const double timeout = planner_.params().obstacle_timeout;
    if (stamp < last_stamp) reject(std::string(what) + " older than the previous one (out of order): ignored");
    else if (now - stamp > timeout) reject(std::string(what) + " " + std::to_string(now - stamp) + " s old (obstacle_timeout " + std::to_string(timeout) + " s): ignored");
    else return true;
    return false;
  }

  void reject(const std::string& why) {
    ROS_WARN_STREAM_THROTTLE(2.0, "local_planner: " << why);
    counters_.last_rejection = why;
    ++counters_.rejections;
  }

  void cycle(const ros::TimerEvent&) {
    // a dynamic_reconfigure change (same spinner thread, already within hard_), between cycles
    if (pending_) planner_.setParams(*pending_);
    pending_.reset();
    const ros::Time stamp = ros::Time::now();
    RobotState s = state_;
    if (!have_odom_) s.stamp = kNever;
    planner_.setRecordRollouts(traj_pub_.getNumSubscribers() > 0);
    if (people_.size() > 0) setFreshPeople(people_, stamp.toSec(), &planner_);
    last_ = planner_.plan(s, request_, stamp.toSec());
    geometry_msgs::Twist cmd;
    cmd.linear.x = last_.v;
    cmd.angular.z = last_.omega;
    cmd_pub_.publish(cmd);
    status_pub_.publish(statusMsg(last_, stamp, np_.base_frame));
    std_msgs::UInt32 n;
    n.data = last_.status.interventions;
    interventions_pub_.publish(n);
    ++counters_.cycles;
    counters_.estops += last_.status.emergency_stop;
    if (last_.status.emergency_stop) ROS_WARN_STREAM_THROTTLE(2.0, "local_planner: " << last_.status.reason);
    if (traj_pub_.getNumSubscribers() > 0)
      traj_pub_.publish(rolloutMarkers(planner_.rollouts(), planner_.chosenRollout(), np_.max_marker_rollouts, np_.odom_frame, stamp));
  }

  void diagnostics(const ros::TimerEvent&) {
    diagnostic_msgs::DiagnosticArray a;
    a.header.stamp = ros::Time::now();
    std::vector<std::string> rates;  // inputs slower than expected
    for (auto& r : rates_) {
      const std::string why = r.second->problem(r.first, a.header.stamp.toSec());
      if (!why.empty()) rates.push_back(why);
    }
    a.status.push_back(diagnosticsMsg(last_.status, counters_, modeName(planner_.params().mode), planner_.obstacleCount(),
                                      planner_.peopleCount(), rates));
    a.status.back().name = "hf_local_planner: " + ros::this_node::getName();
    counters_.reported_rejections = counters_.rejections;
    diag_pub_.publish(a);
  }

  ros::NodeHandle nh_;
  NodeParams np_;
  Limits hard_;  // the start-up limits: live changes never exceed them
  Planner planner_;
  hf_obstacle_map::CloudFilter filter_;
  hf_obstacle_map::PeopleFrames people_;
  tf2_ros::Buffer tf_;
  tf2_ros::TransformListener tf_listener_;
  std::unique_ptr<hf_param_check::DynamicParams<PlannerParams, LocalPlannerConfig>> dyn_;
  std::unique_ptr<PlannerParams> pending_;  // a dynamic_reconfigure change for the next cycle
  ros::Publisher cmd_pub_, status_pub_, interventions_pub_, traj_pub_, diag_pub_;
  std::vector<ros::Subscriber> subs_;
  ros::Timer timer_, diag_timer_;
  RobotState state_;
  bool have_odom_ = false, have_map_ = false;
  Request request_;
  PlanOutput last_;
  std::vector<Point2> pts_, map_pts_, lidar_pts_;  // the planner's = the map's + the raw scan's (while fresh)
  double last_cloud_stamp_ = -1e300, last_lidar_stamp_ = -1e300;
  NodeCounters counters_;
  hf_obstacle_map::RateMonitor cloud_rate_, lidar_rate_, odom_rate_;
  std::vector<std::pair<std::string, hf_obstacle_map::RateMonitor*>> rates_;  // resolved topic, its monitor
};

}  // namespace
}  // namespace hf_local_planner

int main(int argc, char** argv) {
  ros::init(argc, argv, "local_planner");
  ros::NodeHandle nh, pnh("~");
  hf_local_planner::PlannerParams pp;
  hf_local_planner::NodeParams np;
  try {
    hf_local_planner::loadParams(pnh, &pp, &np);
  } catch (const std::exception& e) {
    ROS_FATAL("%s", e.what());
    return 1;
  }
  hf_local_planner::LocalPlannerNode node(nh, pnh, pp, np);
  ros::spin();
  return 0;
}
