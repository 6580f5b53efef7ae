#include "hf_local_planner/ros_adapters.h"
#include <diagnostic_updater/DiagnosticStatusWrapper.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <unordered_set>

#include <hf_geometry/angles.h>
#include <hf_param_check/ros_params.h>
#include <sensor_msgs/point_cloud2_iterator.h>

namespace hf_local_planner {
namespace {
bool isLimit(const std::string& k) {
  return k == "max_v" || k == "min_v" || k == "max_omega" || k == "max_acc" || k == "max_dec" || k == "max_alpha";
}
}  // namespace

void splitParams(const ParamMap& values, const std::string& where, PlannerParams* planner, NodeParams* node) {
  const auto& pd = plannerDeclarations();
  const auto& nd = nodeDeclarations();
  ParamMap pv, nv;
  std::vector<std::string> errors, known = pd.names();
  for (const auto& n : nd.names()) known.push_back(n);
  for (const auto& kv : values) {
    const std::string& key = kv.first;
    std::string mapped = key;
    if (key.rfind("robot/limits/", 0) == 0 && isLimit(key.substr(13))) mapped = key.substr(13);
    else if (key == "robot/footprint_radius") mapped = "footprint_radius";
    else if (key == "robot/base_frame" || key == "robot/odom_frame") mapped = key.substr(6);
    else if (key == "robot/height") mapped = "lidar_body_height";
    else if (key == "sensors/lidar/rate") mapped = "expected_cloud_rate";
    else if (key.rfind("sensors/", 0) == 0 || key.rfind("robot/", 0) == 0) continue;  // rest of robot.yaml
    ParamMap& to = nd.find(mapped) ? nv : pv;
    if (to.count(mapped)) {  // e.g. max_v and robot/limits/max_v
      errors.push_back(key + ": '" + mapped + "' is given twice (robot.yaml is the source of the limits)");
      continue;
    }
    if (!nd.find(mapped) && !pd.find(mapped)) {
      const std::string c = hf_param_check::closestKey(mapped, known);
      errors.push_back("unknown parameter " + key + (c.empty() ? "" : " (did you mean '" + c + "'?)"));
      continue;
    }
    to[mapped] = kv.second;
  }
  if (!errors.empty()) {
    std::string msg = where + ": ";
    for (size_t i = 0; i < errors.size(); ++i) msg += (i ? "; " : "") + errors[i];
    throw ParamError(msg);
  }
  *planner = pd.load(pv, where);
  *node = nd.load(nv, where);
}

void loadParams(const ros::NodeHandle& pnh, PlannerParams* planner, NodeParams* node) {
  // flatten the namespaces robot.yaml brings (robot/limits/..., sensors/...) into "a/b/c" keys
  ParamMap flat;
  std::vector<std::string> names;
  pnh.getParamNames(names);
  const std::string ns = pnh.getNamespace() + "/";
  for (const auto& full : names) {
    if (full.compare(0, ns.size(), ns) != 0) continue;
    // the dynamic_reconfigure server's own namespace: it writes its values there, and a restarted node starts
    // from the launch values (and robot.yaml's limits), not from the last live tuning
    if (full.compare(ns.size(), std::string(kLiveNamespace).size() + 1, std::string(kLiveNamespace) + "/") == 0) continue;
    XmlRpc::XmlRpcValue raw;
    if (pnh.getParam(full, raw)) flat[full.substr(ns.size())] = hf_param_check::fromXmlRpc(raw);
  }
  splitParams(flat, pnh.getNamespace(), planner, node);
}

double yawOf(const geometry_msgs::Quaternion& q) { return hf_geometry::yawFromQuaternion(q.x, q.y, q.z, q.w); }

RobotState stateFromOdometry(const nav_msgs::Odometry& m, double now) {
  return RobotState::at(m.pose.pose.position.x, m.pose.pose.position.y, yawOf(m.pose.pose.orientation),
                        m.twist.twist.linear.x, m.twist.twist.angular.z,
                        m.header.stamp.isZero() ? now : m.header.stamp.toSec());
}

std::string odometryJump(const RobotState& prev, const RobotState& next) {
  if (!std::isfinite(prev.x) || !std::isfinite(next.x)) return "";
  const double step = std::hypot(next.x - prev.x, next.y - prev.y);
  const double dt = std::fabs(next.stamp - prev.stamp);
  if (step <= 0.25 + dt * std::max(std::fabs(next.v), std::fabs(prev.v))) return "";
  char buf[128];
  std::snprintf(buf, sizeof(buf), "odometry jumped %.2f m in %.3f s (pose used as it is)", step, dt);
  return buf;
}

void setFreshPeople(const hf_obstacle_map::PeopleFrames& frames, double now, Planner* planner) {
  const auto fresh = frames.collect(now, planner->params().obstacle_timeout, std::numeric_limits<double>::infinity());
  if (fresh.frames == 0) return planner->clearPeople();
  std::vector<Point2> c;
  for (const auto& p : fresh.centres) c.push_back({p.x(), p.y()});
  planner->setPeople(c, fresh.oldest_stamp);
}

hf_obstacle_map::FilterParams lidarFilterParams(const PlannerParams& planner, const NodeParams& node) {
  hf_obstacle_map::FilterParams f;
  f.footprint_radius = planner.footprint_radius;
  f.body_margin = node.lidar_body_margin;
  f.body_height = node.lidar_body_height;
  f.ground_z = node.lidar_min_z;
  f.ceiling_z = node.lidar_max_z;
  f.max_range = node.lidar_max_range;
  f.voxel_leaf = 0.0;  // one point per lidar_cell cell of odom instead (pointsToOdomCells)
  f.validate();
  return f;
}

PlannerParams withinLimits(PlannerParams p, const Limits& hard) {
  p.limits.max_v = std::min(p.limits.max_v, hard.max_v);
  p.limits.max_omega = std::min(p.limits.max_omega, hard.max_omega);
  p.goal_max_v = std::min(p.goal_max_v, hard.max_v);
  return p;
}

void cloudToOdom(const sensor_msgs::PointCloud2& m, const Eigen::Isometry3d& T, std::vector<Point2>* out,
                 size_t* bad) {
  bool z = false;
  for (const auto& f : m.fields) z = z || (f.name == "z" && f.datatype == sensor_msgs::PointField::FLOAT32);
  out->clear();
  out->reserve(static_cast<size_t>(m.width) * m.height);
  sensor_msgs::PointCloud2ConstIterator<float> ix(m, "x"), iy(m, "y"), iz(m, z ? "z" : "x");
  for (; ix != ix.end(); ++ix, ++iy, ++iz) {
    const Eigen::Vector3d p = T * Eigen::Vector3d(*ix, *iy, z ? *iz : 0.0f);
    if (std::isfinite(p.x()) && std::isfinite(p.y())) out->push_back({p.x(), p.y()});
    else ++*bad;
  }
}

void pointsToOdomCells(const hf_obstacle_map::Cloud& base_points, const Eigen::Isometry3d& odom_T_base, double cell,
                       std::vector<Point2>* out) {
  const double inv = 1.0 / cell;
  out->clear();
  std::unordered_set<int64_t> cells;
  for (const auto& q : base_points.points) {
    const Eigen::Vector3d o = odom_T_base * Eigen::Vector3d(q.x, q.y, q.z);
    const int64_t cx = static_cast<int64_t>(std::floor(o.x() * inv)), cy = static_cast<int64_t>(std::floor(o.y() * inv));
    if (cells.insert(cx * 2000003LL + cy).second) out->push_back({(cx + 0.5) * cell, (cy + 0.5) * cell});
  }
}

hf_msgs::PlannerStatus statusMsg(const PlanOutput& o, const ros::Time& stamp, const std::string& frame) {
  hf_msgs::PlannerStatus st;
  st.header.stamp = stamp;
  st.header.frame_id = frame;
  st.mode = o.status.mode;
  st.emergency_stop = o.status.emergency_stop;
  st.intervened = o.status.intervened;
  st.interventions = o.status.interventions;
  st.sampled_trajectories = o.status.sampled;
  st.admissible_trajectories = o.status.admissible_count;
  st.min_clearance = std::isfinite(o.status.min_clearance) ? o.status.min_clearance : 1e6f;
  st.cycle_ms = o.status.cycle_ms;
  st.reason = o.status.reason;
  return st;
}

visualization_msgs::MarkerArray rolloutMarkers(const std::vector<Rollout>& rs, int chosen, int max_rollouts,
                                               const std::string& frame, const ros::Time& stamp) {
  auto point = [](const Point2& p) {
    geometry_msgs::Point q;
    q.x = p.x;
    q.y = p.y;
    return q;
  };
  visualization_msgs::Marker all;
  all.header.stamp = stamp;
  all.header.frame_id = frame;
  all.ns = "sampled";
  all.type = visualization_msgs::Marker::LINE_LIST;
  all.pose.orientation.w = 1.0;
  all.scale.x = 0.01;
  all.lifetime = ros::Duration(0.5);
  const size_t step = std::max<size_t>(1, rs.size() / static_cast<size_t>(max_rollouts));
  for (size_t i = 0; i < rs.size(); i += step) {
    std_msgs::ColorRGBA c;
    c.a = 0.6f;
    c.r = rs[i].admissible ? 0.1f : 0.9f;
    c.g = rs[i].admissible ? 0.8f : 0.1f;
    c.b = 0.1f;
    for (size_t k = 1; k < rs[i].points.size(); ++k) {
      all.points.push_back(point(rs[i].points[k - 1]));
      all.points.push_back(point(rs[i].points[k]));
      all.colors.insert(all.colors.end(), 2, c);
    }
  }
  all.action = all.points.empty() ? visualization_msgs::Marker::DELETE : visualization_msgs::Marker::ADD;
  visualization_msgs::Marker best = all;
  best.ns = "chosen";
  best.type = visualization_msgs::Marker::LINE_STRIP;
  best.points.clear();
  best.colors.clear();
  best.scale.x = 0.04;
  best.color.b = 1.0f;
  best.color.a = 1.0f;
  if (chosen >= 0 && chosen < static_cast<int>(rs.size()))
    for (const auto& p : rs[chosen].points) best.points.push_back(point(p));
  best.action = best.points.size() >= 2 ? visualization_msgs::Marker::ADD : visualization_msgs::Marker::DELETE;
  visualization_msgs::MarkerArray arr;
  arr.markers = {all, best};
  return arr;
}

diagnostic_msgs::DiagnosticStatus diagnosticsMsg(const PlanStatus& st, const NodeCounters& c, const std::string& mode,
                                                 size_t obstacle_points, size_t people,
                                                 const std::vector<std::string>& slow_inputs) {
  diagnostic_updater::DiagnosticStatusWrapper d;
  d.hardware_id = "local_planner";
  const bool new_rejections = c.rejections > c.reported_rejections;
  d.level = st.emergency_stop ? diagnostic_msgs::DiagnosticStatus::ERROR
            : (st.intervened || new_rejections || !slow_inputs.empty()) ? diagnostic_msgs::DiagnosticStatus::WARN
                                                                       : diagnostic_msgs::DiagnosticStatus::OK;
  d.message = st.reason.empty() ? "nominal" : st.reason;
  if (new_rejections)
    d.message += "; " + std::to_string(c.rejections - c.reported_rejections) +
                 " inputs rejected since the last report (last: " + c.last_rejection + ")";
  for (const auto& s : slow_inputs) d.message += "; input rate low: " + s;
  d.add("mode", mode);
  d.add("cycles", std::to_string(c.cycles));
  d.add("interventions", std::to_string(st.interventions));
  d.add("emergency_stops", std::to_string(c.estops));
  d.add("last_cycle_ms", std::to_string(st.cycle_ms));
  d.add("min_clearance_m", std::to_string(st.min_clearance));
  d.add("obstacle_clouds", std::to_string(c.clouds));
  d.add("obstacle_points", std::to_string(obstacle_points));
  d.add("lidar_clouds", std::to_string(c.lidar_clouds));
  d.add("lidar_points (raw scan cells in use)", std::to_string(c.lidar_points));
  d.add("empty_clouds (free space)", std::to_string(c.empty_clouds));
  d.add("people (detected, in use)", std::to_string(people));
  d.add("people the path may pass (last cycle)", std::to_string(st.people));
  d.add("dropped_non_finite_points", std::to_string(c.dropped));
  d.add("rejected_inputs", std::to_string(c.rejections));
  d.add("last_rejection", c.last_rejection);
  for (const auto& m : c.malformed) d.add("malformed frames (do not deserialize): " + m.first, std::to_string(m.second));
  return d;
}

}  // namespace hf_local_planner
