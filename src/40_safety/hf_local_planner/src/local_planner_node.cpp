// local_planner_node: thin ROS wrapper around hf_local_planner::Planner.
// Subscribes following/cmd_request, following/local_goal, obstacles/points, lidar/points (the raw scan, see
// lidar_obstacles), odom, perception/{fisheye,rgbd}/persons (people for the navigation function, when
// nav_people_radius > 0, and walking people in the rollouts, when people_predict_decel > 0); publishes cmd_vel
// (the only publisher of it), local_planner/status, local_planner/interventions,
// local_planner/trajectories (only when subscribed) and diagnostics.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/Twist.h>
#include <hf_msgs/PersonArray.h>
#include <hf_msgs/PlannerStatus.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>
#include <sensor_msgs/point_cloud2_iterator.h>
#include <std_msgs/UInt32.h>
#include <tf2/LinearMath/Matrix3x3.h>
#include <tf2/LinearMath/Quaternion.h>
#include <tf2/LinearMath/Transform.h>
#include <tf2_geometry_msgs/tf2_geometry_msgs.h>
#include <tf2_ros/transform_listener.h>
#include <visualization_msgs/MarkerArray.h>

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <memory>
#include <sstream>
#include <unordered_set>

#include "hf_local_planner/planner.h"

using hf_local_planner::ParamError;
using hf_local_planner::ParamMap;
using hf_local_planner::ParamValue;

namespace {

// Node-level (ROS-only) parameters, beside the planner's.
struct NodeParams {
  std::string odom_frame = "odom";
  std::string base_frame = "base_link";
  double tf_timeout = 0.0;          // s, waiting for a transform of a goal / cloud (0 = what tf has now)
  int max_marker_rollouts = 60;     // rollouts drawn on local_planner/trajectories
  double diagnostics_period = 1.0;  // s
  // The latest raw lidar scan (lidar/points) is added to the obstacle map's points for the planner and its
  // e-stop: the rolling OctoMap needs several hits before a cell that was seen free becomes occupied, so a
  // person walking toward the robot was often missing from obstacles/points (and the map's body crop hides
  // everything within 0.1 m of the footprint).
  bool lidar_obstacles = true;
  double lidar_min_z = 0.08;       // m in base_link: lower points are the floor
  double lidar_max_z = 1.80;       // m in base_link: higher points are ceiling / overhead
  double lidar_max_range = 4.0;    // m (xy from base_link): farther points are left to the map
  double lidar_body_margin = 0.0;  // m: points closer than footprint_radius + this are the robot itself
  double lidar_cell = 0.05;        // m: the scan is reduced to one point per cell of this grid (odom)
};

const std::vector<std::string> kNodeKeys = {
    "odom_frame",  "base_frame",  "tf_timeout",      "max_marker_rollouts", "diagnostics_period", "lidar_obstacles",
    "lidar_min_z", "lidar_max_z", "lidar_max_range", "lidar_body_margin",   "lidar_cell"};

constexpr double kLidarTfSlack = 0.1;  // s: odom pose at most this far from a raw scan's stamp

bool xml_to_value(XmlRpc::XmlRpcValue& v, ParamValue* out) {
  switch (v.getType()) {
    case XmlRpc::XmlRpcValue::TypeBoolean: *out = static_cast<bool>(v); return true;
    case XmlRpc::XmlRpcValue::TypeInt: *out = static_cast<int>(v); return true;
    case XmlRpc::XmlRpcValue::TypeDouble: *out = static_cast<double>(v); return true;
    case XmlRpc::XmlRpcValue::TypeString: *out = static_cast<std::string>(v); return true;
    default: return false;
  }
}

double as_double(const ParamValue& v) {
  if (std::holds_alternative<int>(v)) return std::get<int>(v);
  if (std::holds_alternative<double>(v)) return std::get<double>(v);
  throw ParamError("must be a number");
}

// Read every private parameter once; robot.yaml's tree (robot/..., sensors/...) may be loaded into the
// private namespace: robot/limits/* and robot/footprint_radius feed the planner, robot/base_frame and
// robot/odom_frame the node, the rest of robot.yaml is ignored. Anything else unknown is fatal.
void load_params(ros::NodeHandle& pnh, hf_local_planner::PlannerParams* pp, NodeParams* np) {
  const std::string ns = pnh.getNamespace() + "/";
  std::vector<std::string> names;
  pnh.getParamNames(names);
  ParamMap planner_values;
  std::vector<std::string> known;
  for (const auto& i : hf_local_planner::param_infos()) known.push_back(i.name);
  known.insert(known.end(), kNodeKeys.begin(), kNodeKeys.end());
  std::map<std::string, ParamValue> node_values;
  std::vector<std::string> errors;
  for (const auto& full : names) {
    if (full.compare(0, ns.size(), ns) != 0) continue;
    std::string key = full.substr(ns.size());
    XmlRpc::XmlRpcValue raw;
    if (!pnh.getParam(key, raw)) continue;
    ParamValue v;
    std::string mapped = key;
    if (key.rfind("robot/limits/", 0) == 0) mapped = key.substr(13);
    else if (key == "robot/footprint_radius") mapped = "footprint_radius";
    else if (key == "robot/base_frame") mapped = "base_frame";
    else if (key == "robot/odom_frame") mapped = "odom_frame";
    else if (key.rfind("sensors/", 0) == 0 || key == "robot/height") continue;  // rest of robot.yaml
    if (!xml_to_value(raw, &v)) {
      errors.push_back(key + " has an unsupported type (lists / dicts are not parameters of this node)");
      continue;
    }
    if (planner_values.count(mapped) || node_values.count(mapped)) {  // e.g. max_v and robot/limits/max_v
      errors.push_back(key + ": '" + mapped + "' is given twice (robot.yaml is the source of the limits)");
      continue;
    }
    if (std::find(kNodeKeys.begin(), kNodeKeys.end(), mapped) != kNodeKeys.end()) node_values[mapped] = v;
    else if (std::find(known.begin(), known.end(), mapped) != known.end()) planner_values[mapped] = v;
    else {
      const std::string c = hf_local_planner::closest_key(mapped, known);
      errors.push_back("unknown parameter " + key + (c.empty() ? "" : " (did you mean '" + c + "'?)"));
    }
  }
  if (!errors.empty()) {
    std::string msg = pnh.getNamespace() + ": ";
    for (size_t i = 0; i < errors.size(); ++i) msg += (i ? "; " : "") + errors[i];
    throw ParamError(msg);
  }
  *pp = hf_local_planner::parse_params(planner_values, pnh.getNamespace());
  try {
    for (const auto& kv : node_values) {
      const std::string& k = kv.first;
      if (k == "odom_frame" || k == "base_frame") {
        if (!std::holds_alternative<std::string>(kv.second) || std::get<std::string>(kv.second).empty())
          throw ParamError(k + " must be a non-empty string");
        (k == "odom_frame" ? np->odom_frame : np->base_frame) = std::get<std::string>(kv.second);
      } else if (k == "tf_timeout") {
        np->tf_timeout = as_double(kv.second);
        if (!(np->tf_timeout >= 0 && np->tf_timeout <= 0.05)) throw ParamError("tf_timeout must be in [0, 0.05] s");
      } else if (k == "max_marker_rollouts") {
        if (!std::holds_alternative<int>(kv.second) || std::get<int>(kv.second) < 1)
          throw ParamError("max_marker_rollouts must be an int >= 1");
        np->max_marker_rollouts = std::get<int>(kv.second);
      } else if (k == "diagnostics_period") {
        np->diagnostics_period = as_double(kv.second);
        if (!(np->diagnostics_period > 0 && std::isfinite(np->diagnostics_period)))
          throw ParamError("diagnostics_period must be > 0");
      } else if (k == "lidar_obstacles") {
        if (!std::holds_alternative<bool>(kv.second)) throw ParamError("lidar_obstacles must be a bool");
        np->lidar_obstacles = std::get<bool>(kv.second);
      } else if (k == "lidar_min_z" || k == "lidar_max_z") {
        const double v = as_double(kv.second);
        if (!std::isfinite(v) || std::fabs(v) > 10.0) throw ParamError(k + " must be finite, within +-10 m");
        (k == "lidar_min_z" ? np->lidar_min_z : np->lidar_max_z) = v;
      } else if (k == "lidar_max_range") {
        np->lidar_max_range = as_double(kv.second);
        if (!(np->lidar_max_range > 0 && np->lidar_max_range <= 50.0))
          throw ParamError("lidar_max_range must be in (0, 50] m");
      } else if (k == "lidar_body_margin") {
        np->lidar_body_margin = as_double(kv.second);
        if (!(np->lidar_body_margin >= 0 && np->lidar_body_margin <= 0.5))
          throw ParamError("lidar_body_margin must be in [0, 0.5] m");
      } else if (k == "lidar_cell") {
        np->lidar_cell = as_double(kv.second);
        if (!(np->lidar_cell >= 0.01 && np->lidar_cell <= 0.5)) throw ParamError("lidar_cell must be in [0.01, 0.5] m");
      }
    }
    if (!(np->lidar_min_z < np->lidar_max_z)) throw ParamError("lidar_min_z must be below lidar_max_z");
  } catch (const ParamError& e) {
    throw ParamError(pnh.getNamespace() + ": " + e.what());
  }
}

double yaw_of(const geometry_msgs::Quaternion& q) {
  const double n = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
  if (!(n > 1e-6) || !std::isfinite(n)) return NAN;
  tf2::Quaternion t(q.x / n, q.y / n, q.z / n, q.w / n);
  double r, p, y;
  tf2::Matrix3x3(t).getRPY(r, p, y);
  return y;
}

class LocalPlannerNode {
 public:
  LocalPlannerNode(ros::NodeHandle& nh, ros::NodeHandle& pnh, const hf_local_planner::PlannerParams& pp,
                   const NodeParams& np)
      : nh_(nh), np_(np), planner_(pp), tf_listener_(tf_buffer_) {
    cmd_pub_ = nh_.advertise<geometry_msgs::Twist>("cmd_vel", 1);
    status_pub_ = nh_.advertise<hf_msgs::PlannerStatus>("local_planner/status", 1);
    interventions_pub_ = nh_.advertise<std_msgs::UInt32>("local_planner/interventions", 1);
    traj_pub_ = nh_.advertise<visualization_msgs::MarkerArray>("local_planner/trajectories", 1);
    diag_pub_ = nh_.advertise<diagnostic_msgs::DiagnosticArray>("diagnostics", 1);
    odom_sub_ = nh_.subscribe("odom", 5, &LocalPlannerNode::odom_cb, this, ros::TransportHints().tcpNoDelay());
    cloud_sub_ = nh_.subscribe("obstacles/points", 2, &LocalPlannerNode::cloud_cb, this);
    if (np_.lidar_obstacles)
      lidar_sub_ = nh_.subscribe("lidar/points", 1, &LocalPlannerNode::lidar_cb, this, ros::TransportHints().tcpNoDelay());
    cmd_sub_ = nh_.subscribe("following/cmd_request", 5, &LocalPlannerNode::cmd_cb, this);
    goal_sub_ = nh_.subscribe("following/local_goal", 5, &LocalPlannerNode::goal_cb, this);
    if (pp.nav_people_radius > 0 || pp.people_predict_decel > 0) {
      // one subscription per camera; people seen by both count twice in the navigation function
      // (harmless: two circles) and once in the people tracks (merged)
      for (const char* topic : {"perception/fisheye/persons", "perception/rgbd/persons"}) {
        const size_t k = people_subs_.size();
        people_.emplace_back();
        people_subs_.push_back(nh_.subscribe<hf_msgs::PersonArray>(
            topic, 2, [this, k](const hf_msgs::PersonArray::ConstPtr& m) { persons_cb(k, m); }));
      }
    }
    timer_ = nh_.createTimer(ros::Duration(pp.control_period), &LocalPlannerNode::cycle, this);
    diag_timer_ = nh_.createTimer(ros::Duration(np.diagnostics_period), &LocalPlannerNode::diagnostics, this);
    (void)pnh;
    ROS_INFO("local_planner: mode=%s margin=%.2f m footprint=%.2f m period=%.3f s e-stop=%s raw lidar=%s",
             hf_local_planner::mode_name(pp.mode).c_str(), pp.safety_margin, pp.footprint_radius, pp.control_period,
             pp.emergency_stop ? "on" : "OFF", np.lidar_obstacles ? "on" : "off");
  }

 private:
  void odom_cb(const nav_msgs::Odometry::ConstPtr& m) {
    if (!m->header.frame_id.empty() && m->header.frame_id != np_.odom_frame) {
      reject("odometry in frame '" + m->header.frame_id + "', expected '" + np_.odom_frame + "'");
      return;
    }
    hf_local_planner::RobotState s;
    s.x = m->pose.pose.position.x;
    s.y = m->pose.pose.position.y;
    s.yaw = yaw_of(m->pose.pose.orientation);
    s.v = m->twist.twist.linear.x;
    s.omega = m->twist.twist.angular.z;
    s.stamp = m->header.stamp.isZero() ? ros::Time::now().toSec() : m->header.stamp.toSec();
    // A pose step the reported speeds cannot explain (wheel odometry reset, a driver's jump): reported with
    // its size in diagnostics (WARN); the pose is used as it is, tf carries the same jump to the obstacles.
    if (have_odom_ && std::isfinite(s.x) && std::isfinite(state_.x)) {
      const double step = std::hypot(s.x - state_.x, s.y - state_.y);
      const double dt = std::fabs(s.stamp - state_.stamp);
      if (step > 0.25 + dt * std::max(std::fabs(s.v), std::fabs(state_.v))) {
        char buf[128];
        std::snprintf(buf, sizeof(buf), "odometry jumped %.2f m in %.3f s (pose used as it is)", step, dt);
        reject(buf);
      }
    }
    state_ = s;  // non-finite values are caught by the planner (emergency stop with a reason)
    have_odom_ = true;
  }

  void cloud_cb(const sensor_msgs::PointCloud2::ConstPtr& m) {
    const double now = ros::Time::now().toSec();
    const double stamp = m->header.stamp.isZero() ? now : m->header.stamp.toSec();
    if (!usable_stamp("obstacle cloud", stamp, last_cloud_stamp_, now)) return;
    bool has_x = false, has_y = false;
    for (const auto& f : m->fields) {
      if (f.name == "x") has_x = f.datatype == sensor_msgs::PointField::FLOAT32;
      if (f.name == "y") has_y = f.datatype == sensor_msgs::PointField::FLOAT32;
    }
    if (!has_x || !has_y) {
      reject("obstacle cloud without float32 x/y fields: ignored");
      return;
    }
    tf2::Transform T;
    T.setIdentity();
    if (m->header.frame_id != np_.odom_frame) {
      if (m->header.frame_id.empty()) {
        reject("obstacle cloud without frame_id: ignored");
        return;
      }
      try {
        const auto ts = tf_buffer_.lookupTransform(np_.odom_frame, m->header.frame_id, m->header.stamp,
                                                   ros::Duration(np_.tf_timeout));
        tf2::fromMsg(ts.transform, T);
      } catch (const tf2::TransformException& e) {
        reject("obstacle cloud in frame '" + m->header.frame_id + "' cannot be transformed to '" + np_.odom_frame +
               "': " + e.what());
        return;
      }
    }
    map_pts_.clear();
    map_pts_.reserve(static_cast<size_t>(m->width) * m->height);
    sensor_msgs::PointCloud2ConstIterator<float> ix(*m, "x"), iy(*m, "y");
    sensor_msgs::PointCloud2ConstIterator<float> iz(*m, has_z(*m) ? "z" : "x");
    const bool z = has_z(*m);
    size_t bad = 0;
    for (; ix != ix.end(); ++ix, ++iy, ++iz) {
      const tf2::Vector3 p = T * tf2::Vector3(*ix, *iy, z ? *iz : 0.0f);
      if (std::isfinite(p.x()) && std::isfinite(p.y())) map_pts_.push_back({p.x(), p.y()});
      else ++bad;
    }
    last_cloud_stamp_ = stamp;
    have_map_ = true;
    if (map_pts_.empty()) ++empty_clouds_;
    dropped_ += bad;
    ++clouds_;
    commit_obstacles(now);
  }

  // The raw scan: floor / ceiling / the robot itself / far points dropped, the rest in odom, one point per
  // lidar_cell cell. Added to the map's points (commit_obstacles); it does not make stale map data fresh.
  void lidar_cb(const sensor_msgs::PointCloud2::ConstPtr& m) {
    const double now = ros::Time::now().toSec();
    if (m->header.stamp.isZero() || m->header.frame_id.empty()) {
      reject("lidar cloud without stamp or frame_id: ignored");
      return;
    }
    const double stamp = m->header.stamp.toSec();
    if (!usable_stamp("lidar cloud", stamp, last_lidar_stamp_, now)) return;
    bool has_x = false, has_y = false, has_zf = false;
    for (const auto& f : m->fields) {
      if (f.name == "x") has_x = f.datatype == sensor_msgs::PointField::FLOAT32;
      if (f.name == "y") has_y = f.datatype == sensor_msgs::PointField::FLOAT32;
      if (f.name == "z") has_zf = f.datatype == sensor_msgs::PointField::FLOAT32;
    }
    if (!has_x || !has_y || !has_zf) {
      reject("lidar cloud without float32 x/y/z fields: ignored");
      return;
    }
    if (static_cast<size_t>(m->row_step) * m->height != m->data.size() ||
        static_cast<size_t>(m->point_step) * m->width > m->row_step) {
      reject("malformed lidar cloud: ignored");
      return;
    }
    tf2::Transform base_T_s, odom_T_base;
    try {
      tf2::fromMsg(tf_buffer_.lookupTransform(np_.base_frame, m->header.frame_id, m->header.stamp,
                                              ros::Duration(np_.tf_timeout)).transform, base_T_s);
      geometry_msgs::TransformStamped ob;
      try {
        ob = tf_buffer_.lookupTransform(np_.odom_frame, np_.base_frame, m->header.stamp, ros::Duration(np_.tf_timeout));
      } catch (const tf2::ExtrapolationException&) {
        // odometry not yet at the scan stamp (this loop never waits long for tf): the latest pose, if it is
        // within kLidarTfSlack of the stamp (a pose slightly older than the scan puts the points closer to
        // the robot's current position when it drives toward them)
        ob = tf_buffer_.lookupTransform(np_.odom_frame, np_.base_frame, ros::Time(0));
        if (std::fabs((ob.header.stamp - m->header.stamp).toSec()) > kLidarTfSlack) throw;
      }
      tf2::fromMsg(ob.transform, odom_T_base);
    } catch (const tf2::TransformException& e) {
      reject("lidar cloud in frame '" + m->header.frame_id + "' cannot be transformed: " + e.what());
      return;
    }
    const double crop = planner_.params().footprint_radius + np_.lidar_body_margin;
    const double inv = 1.0 / np_.lidar_cell;
    lidar_pts_.clear();
    lidar_cells_.clear();
    sensor_msgs::PointCloud2ConstIterator<float> ix(*m, "x"), iy(*m, "y"), iz(*m, "z");
    for (; ix != ix.end(); ++ix, ++iy, ++iz) {
      if (!std::isfinite(*ix) || !std::isfinite(*iy) || !std::isfinite(*iz)) continue;
      const tf2::Vector3 b = base_T_s * tf2::Vector3(*ix, *iy, *iz);
      if (b.z() < np_.lidar_min_z || b.z() > np_.lidar_max_z) continue;
      const double r = std::hypot(b.x(), b.y());
      if (r < crop || r > np_.lidar_max_range) continue;
      const tf2::Vector3 o = odom_T_base * b;
      const int64_t cx = static_cast<int64_t>(std::floor(o.x() * inv)), cy = static_cast<int64_t>(std::floor(o.y() * inv));
      if (!lidar_cells_.insert(cx * 2000003LL + cy).second) continue;
      lidar_pts_.push_back({(cx + 0.5) * np_.lidar_cell, (cy + 0.5) * np_.lidar_cell});
    }
    last_lidar_stamp_ = stamp;
    ++lidar_clouds_;
    commit_obstacles(now);
  }

  // Detected people (torso centres in the camera frame) -> odom, for the navigation function and the
  // walking people in the rollouts.
  struct PeopleSet {
    double stamp = hf_local_planner::kNever;
    std::vector<hf_local_planner::Point2> centres;
  };
  void persons_cb(size_t k, const hf_msgs::PersonArray::ConstPtr& m) {
    if (m->header.stamp.isZero() || m->header.frame_id.empty()) {
      reject("persons without stamp or frame_id: ignored");
      return;
    }
    std::vector<hf_local_planner::Point2> c;
    bool any = false;
    for (const auto& p : m->persons) any = any || (std::isfinite(p.position.x) && std::isfinite(p.position.z));
    if (any) {
      tf2::Transform T;
      try {
        tf2::fromMsg(tf_buffer_.lookupTransform(np_.odom_frame, m->header.frame_id, m->header.stamp,
                                                ros::Duration(np_.tf_timeout)).transform, T);
      } catch (const tf2::TransformException&) {
        try {  // odometry not yet at the image stamp: the latest pose (people move slowly next to 0.1 s)
          const auto ts = tf_buffer_.lookupTransform(np_.odom_frame, m->header.frame_id, ros::Time(0));
          if (std::fabs((ts.header.stamp - m->header.stamp).toSec()) > kLidarTfSlack) throw;
          tf2::fromMsg(ts.transform, T);
        } catch (const tf2::TransformException& e2) {
          reject("persons in frame '" + m->header.frame_id + "' cannot be transformed: " + e2.what());
          return;
        }
      }
      for (const auto& p : m->persons) {
        if (!std::isfinite(p.position.x) || !std::isfinite(p.position.y) || !std::isfinite(p.position.z)) continue;
        const tf2::Vector3 o = T * tf2::Vector3(p.position.x, p.position.y, p.position.z);
        c.push_back({o.x(), o.y()});
      }
    }
    people_[k].stamp = m->header.stamp.toSec();
    people_[k].centres.swap(c);
  }

  // The people of every camera whose last frame is fresh; the stamp is the oldest of those frames.
  void commit_people(double now) {
    if (people_.empty()) return;
    std::vector<hf_local_planner::Point2> all;
    double oldest = hf_local_planner::kNever;
    for (const auto& ps : people_) {
      if (!(now - ps.stamp <= planner_.params().obstacle_timeout)) continue;
      all.insert(all.end(), ps.centres.begin(), ps.centres.end());
      oldest = std::isfinite(oldest) ? std::min(oldest, ps.stamp) : ps.stamp;
    }
    // fresh frames with nobody in them are news too (the people tracks drop whoever left)
    if (!std::isfinite(oldest)) planner_.clear_people();
    else planner_.set_people(all, oldest);
  }

  // The planner (and its e-stop) get the map's points plus the latest raw scan while that is fresh. The
  // stamp is the map's: stale or missing map data stop the robot exactly as before.
  void commit_obstacles(double now) {
    if (!have_map_) return;
    const bool lidar_fresh = np_.lidar_obstacles && now - last_lidar_stamp_ <= planner_.params().obstacle_timeout;
    pts_.assign(map_pts_.begin(), map_pts_.end());
    if (lidar_fresh) pts_.insert(pts_.end(), lidar_pts_.begin(), lidar_pts_.end());
    planner_.set_obstacles(pts_, last_cloud_stamp_);
    committed_lidar_points_ = lidar_fresh ? lidar_pts_.size() : 0;
  }

  static bool has_z(const sensor_msgs::PointCloud2& m) {
    for (const auto& f : m.fields)
      if (f.name == "z" && f.datatype == sensor_msgs::PointField::FLOAT32) return true;
    return false;
  }

  void cmd_cb(const geometry_msgs::Twist::ConstPtr& m) {
    const double now = ros::Time::now().toSec();
    // validation (NaN, huge values) is the planner's: it rejects and brakes with a reason
    request_ = hf_local_planner::Request::velocity(m->linear.x, m->angular.z, now);
  }

  void goal_cb(const geometry_msgs::PoseStamped::ConstPtr& m) {
    const double now = ros::Time::now().toSec();
    const auto& p = m->pose.position;
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
      reject("local goal with non-finite position: rejected");
      return;
    }
    if (m->header.frame_id.empty()) {
      reject("local goal without frame_id: rejected");
      return;
    }
    geometry_msgs::PoseStamped g;
    if (m->header.frame_id == np_.odom_frame) {
      g = *m;
    } else {
      try {
        g = tf_buffer_.transform(*m, np_.odom_frame, ros::Duration(np_.tf_timeout));
      } catch (const tf2::TransformException& e) {
        reject("local goal in frame '" + m->header.frame_id + "' cannot be transformed to '" + np_.odom_frame +
               "': " + e.what() + ": rejected");
        return;
      }
    }
    request_ = hf_local_planner::Request::goal(g.pose.position.x, g.pose.position.y, now, yaw_of(g.pose.orientation));
  }

  // A cloud older than the previous one (out of order) or than obstacle_timeout is rejected, with the reason.
  bool usable_stamp(const char* what, double stamp, double last_stamp, double now) {
    if (stamp < last_stamp) {
      reject(std::string(what) + " older than the previous one (out of order): ignored");
      return false;
    }
    if (now - stamp > planner_.params().obstacle_timeout) {
      char buf[160];
      std::snprintf(buf, sizeof(buf), "%s %.3f s old (obstacle_timeout %.3f s): ignored", what, now - stamp,
                    planner_.params().obstacle_timeout);
      reject(buf);
      return false;
    }
    return true;
  }

  void reject(const std::string& why) {
    ROS_WARN_STREAM_THROTTLE(2.0, "local_planner: " << why);
    last_rejection_ = why;
    ++rejections_;
  }

  void cycle(const ros::TimerEvent&) {
    const ros::Time stamp = ros::Time::now();
    const double now = stamp.toSec();
    hf_local_planner::RobotState s = state_;
    if (!have_odom_) s.stamp = hf_local_planner::kNever;
    planner_.set_record_rollouts(traj_pub_.getNumSubscribers() > 0);
    commit_people(now);
    const hf_local_planner::PlanOutput o = planner_.plan(s, request_, now);
    geometry_msgs::Twist cmd;
    cmd.linear.x = o.v;
    cmd.angular.z = o.omega;
    cmd_pub_.publish(cmd);
    hf_msgs::PlannerStatus st;
    st.header.stamp = stamp;
    st.header.frame_id = np_.base_frame;
    st.mode = o.status.mode;
    st.emergency_stop = o.status.emergency_stop;
    st.intervened = o.status.intervened;
    st.interventions = o.status.interventions;
    st.sampled_trajectories = o.status.sampled;
    st.admissible_trajectories = o.status.admissible_count;
    st.min_clearance = std::isfinite(o.status.min_clearance) ? o.status.min_clearance : 1e6f;
    st.cycle_ms = o.status.cycle_ms;
    st.reason = o.status.reason;
    status_pub_.publish(st);
    std_msgs::UInt32 n;
    n.data = o.status.interventions;
    interventions_pub_.publish(n);
    last_ = o;
    ++cycles_;
    if (o.status.emergency_stop) ++estops_;
    if (o.status.emergency_stop || !o.status.reason.empty())
      ROS_DEBUG_STREAM_THROTTLE(1.0, "local_planner: " << o.status.reason);
    if (o.status.emergency_stop) ROS_WARN_STREAM_THROTTLE(2.0, "local_planner: " << o.status.reason);
    if (traj_pub_.getNumSubscribers() > 0) publish_rollouts(stamp);
  }

  void publish_rollouts(const ros::Time& stamp) {
    visualization_msgs::MarkerArray arr;
    const auto& rs = planner_.rollouts();
    visualization_msgs::Marker all;
    all.header.stamp = stamp;
    all.header.frame_id = np_.odom_frame;
    all.ns = "sampled";
    all.id = 0;
    all.type = visualization_msgs::Marker::LINE_LIST;
    all.action = visualization_msgs::Marker::ADD;
    all.pose.orientation.w = 1.0;
    all.scale.x = 0.01;
    all.lifetime = ros::Duration(0.5);
    const size_t step = std::max<size_t>(1, rs.size() / static_cast<size_t>(np_.max_marker_rollouts));
    for (size_t i = 0; i < rs.size(); i += step) {
      std_msgs::ColorRGBA c;
      c.a = 0.6f;
      c.r = rs[i].admissible ? 0.1f : 0.9f;
      c.g = rs[i].admissible ? 0.8f : 0.1f;
      c.b = 0.1f;
      for (size_t k = 1; k < rs[i].points.size(); ++k) {
        geometry_msgs::Point a, b;
        a.x = rs[i].points[k - 1].x;
        a.y = rs[i].points[k - 1].y;
        b.x = rs[i].points[k].x;
        b.y = rs[i].points[k].y;
        all.points.push_back(a);
        all.points.push_back(b);
        all.colors.push_back(c);
        all.colors.push_back(c);
      }
    }
    if (all.points.empty()) all.action = visualization_msgs::Marker::DELETE;
    arr.markers.push_back(all);
    visualization_msgs::Marker best = all;
    best.ns = "chosen";
    best.type = visualization_msgs::Marker::LINE_STRIP;
    best.points.clear();
    best.colors.clear();
    best.scale.x = 0.04;
    best.color.b = 1.0f;
    best.color.a = 1.0f;
    const int c = planner_.chosen_rollout();
    if (c >= 0 && c < static_cast<int>(rs.size())) {
      for (const auto& p : rs[c].points) {
        geometry_msgs::Point q;
        q.x = p.x;
        q.y = p.y;
        best.points.push_back(q);
      }
    }
    best.action = best.points.size() >= 2 ? visualization_msgs::Marker::ADD : visualization_msgs::Marker::DELETE;
    arr.markers.push_back(best);
    traj_pub_.publish(arr);
  }

  void diagnostics(const ros::TimerEvent&) {
    diagnostic_msgs::DiagnosticArray a;
    a.header.stamp = ros::Time::now();
    diagnostic_msgs::DiagnosticStatus d;
    d.name = "hf_local_planner: " + ros::this_node::getName();
    d.hardware_id = "local_planner";
    const auto& st = last_.status;
    d.level = st.emergency_stop ? diagnostic_msgs::DiagnosticStatus::ERROR
              : (st.intervened || rejections_ > reported_rejections_) ? diagnostic_msgs::DiagnosticStatus::WARN
                                                                       : diagnostic_msgs::DiagnosticStatus::OK;
    d.message = st.reason.empty() ? "nominal" : st.reason;
    auto kv = [&](const std::string& k, const std::string& v) {
      diagnostic_msgs::KeyValue x;
      x.key = k;
      x.value = v;
      d.values.push_back(x);
    };
    kv("mode", hf_local_planner::mode_name(planner_.params().mode));
    kv("cycles", std::to_string(cycles_));
    kv("interventions", std::to_string(st.interventions));
    kv("emergency_stops", std::to_string(estops_));
    kv("last_cycle_ms", std::to_string(st.cycle_ms));
    kv("min_clearance_m", std::to_string(st.min_clearance));
    kv("obstacle_clouds", std::to_string(clouds_));
    kv("obstacle_points", std::to_string(planner_.obstacle_count()));
    kv("lidar_clouds", std::to_string(lidar_clouds_));
    kv("lidar_points (raw scan cells in use)", std::to_string(committed_lidar_points_));
    kv("empty_clouds (free space)", std::to_string(empty_clouds_));
    kv("people (detected, in use)", std::to_string(planner_.people_count()));
    kv("people the path may pass (last cycle)", std::to_string(st.people));
    kv("dropped_non_finite_points", std::to_string(dropped_));
    kv("rejected_inputs", std::to_string(rejections_));
    kv("last_rejection", last_rejection_);
    reported_rejections_ = rejections_;
    a.status.push_back(d);
    diag_pub_.publish(a);
  }

  ros::NodeHandle nh_;
  NodeParams np_;
  hf_local_planner::Planner planner_;
  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  ros::Publisher cmd_pub_, status_pub_, interventions_pub_, traj_pub_, diag_pub_;
  ros::Subscriber odom_sub_, cloud_sub_, lidar_sub_, cmd_sub_, goal_sub_;
  std::vector<ros::Subscriber> people_subs_;
  std::vector<PeopleSet> people_;
  ros::Timer timer_, diag_timer_;
  hf_local_planner::RobotState state_;
  bool have_odom_ = false;
  hf_local_planner::Request request_;
  hf_local_planner::PlanOutput last_;
  std::vector<hf_local_planner::Point2> pts_, map_pts_, lidar_pts_;
  std::unordered_set<int64_t> lidar_cells_;
  bool have_map_ = false;
  double last_cloud_stamp_ = -1e300, last_lidar_stamp_ = -1e300;
  size_t lidar_clouds_ = 0, committed_lidar_points_ = 0;
  size_t empty_clouds_ = 0;
  size_t dropped_ = 0, clouds_ = 0, rejections_ = 0, reported_rejections_ = 0, cycles_ = 0, estops_ = 0;
  std::string last_rejection_;
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "local_planner");
  ros::NodeHandle nh, pnh("~");
  hf_local_planner::PlannerParams pp;
  NodeParams np;
  try {
    load_params(pnh, &pp, &np);
  } catch (const std::exception& e) {
    ROS_FATAL("%s", e.what());
    return 1;
  }
  LocalPlannerNode node(nh, pnh, pp, np);
  ros::spin();
  return 0;
}
