#include "hf_obstacle_map/ros_adapters.h"

#include <cmath>

#include <algorithm>

#include <sensor_msgs/point_cloud2_iterator.h>
#include <tf2/exceptions.h>
#include <tf2_eigen/tf2_eigen.h>

#include "hf_obstacle_map/people_frames.h"

namespace hf_obstacle_map {

namespace {
bool hasFloatField(const sensor_msgs::PointCloud2& m, const std::string& name) {
  for (const auto& f : m.fields)
    if (f.name == name) return f.datatype == sensor_msgs::PointField::FLOAT32 && f.count == 1;
  return false;
}
}  // namespace

CloudCheck checkCloud(const sensor_msgs::PointCloud2& m, bool need_z) {
  if (!hasFloatField(m, "x") || !hasFloatField(m, "y") || (need_z && !hasFloatField(m, "z")))
    return {"bad fields", need_z ? "x, y, z must be FLOAT32" : "x, y must be FLOAT32"};
  if (static_cast<std::size_t>(m.row_step) * m.height != m.data.size() ||
      static_cast<std::size_t>(m.point_step) * m.width > m.row_step)
    return {"malformed cloud", "data size does not match width/height/point_step/row_step"};
  if (static_cast<std::size_t>(m.width) * m.height == 0) return {"empty cloud", "0 points"};
  return {};
}

Eigen::Isometry3d lookupIsometry(const tf2_ros::Buffer& tf, const std::string& target, const std::string& source,
                                 const ros::Time& stamp, double timeout, double latest_slack) {
  try {
    return tf2::transformToEigen(tf.lookupTransform(target, source, stamp, ros::Duration(timeout)));
  } catch (const tf2::TransformException&) {
    if (!(latest_slack > 0)) throw;
    const auto latest = tf.lookupTransform(target, source, ros::Time(0));
    if (std::fabs((latest.header.stamp - stamp).toSec()) > latest_slack) throw;
    return tf2::transformToEigen(latest);
  }
}

std::vector<Eigen::Vector3d> personPositions(const hf_msgs::PersonArray& m) {
  std::vector<Eigen::Vector3d> out;
  for (const auto& p : m.persons) {
    const Eigen::Vector3d v(p.position.x, p.position.y, p.position.z);
    if (v.allFinite()) out.push_back(v);
  }
  return out;
}

bool personsToMap(const hf_msgs::PersonArray& m, const tf2_ros::Buffer& tf, const std::string& map_frame,
                  double tf_timeout, double latest_slack, std::vector<Eigen::Vector2d>* out, std::string* error) {
  out->clear();
  if (m.header.stamp.isZero() || m.header.frame_id.empty()) {
    *error = "persons without stamp or frame_id";
    return false;
  }
  const std::vector<Eigen::Vector3d> positions = personPositions(m);
  if (positions.empty()) return true;
  try {
    *out = toMapXY(positions, lookupIsometry(tf, map_frame, m.header.frame_id, m.header.stamp, tf_timeout,
                                             latest_slack));
  } catch (const tf2::TransformException& e) {
    *error = "persons in frame '" + m.header.frame_id + "' cannot be transformed: " + e.what();
    return false;
  }
  return true;
}

sensor_msgs::PointCloud2 floorCellsMsg(const std::vector<Eigen::Vector2f>& cells, const std::string& frame,
                                       const ros::Time& stamp) {
  sensor_msgs::PointCloud2 out;
  out.header.stamp = stamp;
  out.header.frame_id = frame;
  sensor_msgs::PointCloud2Modifier mod(out);
  mod.setPointCloud2FieldsByString(1, "xyz");
  mod.resize(cells.size());
  sensor_msgs::PointCloud2Iterator<float> x(out, "x"), y(out, "y"), z(out, "z");
  for (const auto& c : cells) {
    *x = c.x();
    *y = c.y();
    *z = 0.f;
    ++x;
    ++y;
    ++z;
  }
  out.is_dense = true;
  return out;
}

visualization_msgs::MarkerArray voxelMarkers(const std::vector<Eigen::Vector3f>& voxels, double size, double z0,
                                             double z1, const std::string& ns, const std::string& frame,
                                             const ros::Time& stamp) {
  visualization_msgs::Marker m;
  m.header.stamp = stamp;
  m.header.frame_id = frame;
  m.ns = ns;
  m.id = 0;
  m.type = visualization_msgs::Marker::CUBE_LIST;
  m.action = visualization_msgs::Marker::ADD;
  m.pose.orientation.w = 1.0;
  m.scale.x = m.scale.y = m.scale.z = size;
  m.color.a = 1.0;
  for (const auto& v : voxels) {
    geometry_msgs::Point p;
    p.x = v.x();
    p.y = v.y();
    p.z = v.z();
    m.points.push_back(p);
    std_msgs::ColorRGBA c;
    const double h = std::min(1.0, std::max(0.0, (v.z() - z0) / (z1 - z0)));
    c.r = h;
    c.g = 0.3;
    c.b = 1.0 - h;
    c.a = 0.9;
    m.colors.push_back(c);
  }
  visualization_msgs::MarkerArray arr;
  arr.markers.push_back(m);
  return arr;
}

}  // namespace hf_obstacle_map
