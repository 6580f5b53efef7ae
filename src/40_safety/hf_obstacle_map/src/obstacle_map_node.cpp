// obstacle_map_node: thin ROS wrapper around hf_obstacle_map::CloudFilter + ObstacleMap.
//   lidar/points (PointCloud2, sensor frame) -> obstacles/points (PointCloud2 odom, z = 0),
//   obstacles/markers (MarkerArray), obstacles/filtered_points (base_link, only when subscribed), diagnostics.
//   perception/{fisheye,rgbd}/persons (hf_msgs/PersonArray, when people_radius > 0): voxels hit near a detected
//   person decay when no longer hit (ObstacleMap).
#include <cmath>
#include <map>
#include <memory>
#include <sstream>
#include <string>

#include <diagnostic_msgs/DiagnosticArray.h>
#include <hf_msgs/PersonArray.h>
#include <pcl/common/transforms.h>
#include <pcl_conversions/pcl_conversions.h>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>
#include <sensor_msgs/point_cloud2_iterator.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_ros/transform_listener.h>
#include <visualization_msgs/MarkerArray.h>

#include "hf_obstacle_map/cloud_filter.h"
#include "hf_obstacle_map/obstacle_map.h"
#include "hf_obstacle_map/strict_params.h"

namespace hf_obstacle_map {

class ObstacleMapNode {
 public:
  ObstacleMapNode(ros::NodeHandle& nh, ros::NodeHandle& pnh) : tf_listener_(tf_buffer_) {
    StrictParams p(pnh);
    odom_frame_ = p.getString("odom_frame", "odom");
    base_frame_ = p.getString("base_frame", "base_link");
    FilterParams fp;
    fp.footprint_radius = p.getDouble("footprint_radius", fp.footprint_radius);
    fp.body_margin = p.getDouble("body_margin", fp.body_margin);
    fp.body_height = p.getDouble("body_height", fp.body_height);
    fp.ground_z = p.getDouble("ground_z", fp.ground_z);
    fp.ceiling_z = p.getDouble("ceiling_z", fp.ceiling_z);
    fp.min_range = p.getDouble("min_range", fp.min_range);
    fp.max_range = p.getDouble("max_range", fp.max_range);
    fp.voxel_leaf = p.getDouble("voxel_leaf", fp.voxel_leaf);
    fp.clearing_voxel_leaf = p.getDouble("clearing_voxel_leaf", fp.clearing_voxel_leaf);
    MapParams mp;
    mp.resolution = p.getDouble("resolution", mp.resolution);
    mp.max_ray_range = p.getDouble("max_ray_range", mp.max_ray_range);
    mp.map_radius = p.getDouble("map_radius", mp.map_radius);
    mp.prob_hit = p.getDouble("prob_hit", mp.prob_hit);
    mp.prob_miss = p.getDouble("prob_miss", mp.prob_miss);
    mp.clamp_min = p.getDouble("clamp_min", mp.clamp_min);
    mp.clamp_max = p.getDouble("clamp_max", mp.clamp_max);
    mp.occupancy_threshold = p.getDouble("occupancy_threshold", mp.occupancy_threshold);
    mp.prune_every = p.getInt("prune_every", mp.prune_every);
    mp.people_radius = p.getDouble("people_radius", mp.people_radius);
    mp.dynamic_decay_time = p.getDouble("dynamic_decay_time", mp.dynamic_decay_time);
    mp.publish_dynamic = p.getBool("publish_dynamic", mp.publish_dynamic);
    people_max_age_ = p.getDouble("people_max_age", people_max_age_);
    // The published band is the filter's band (odom z = base_link z on a flat floor) padded by one voxel.
    mp.min_obstacle_z = fp.ground_z - mp.resolution;
    mp.max_obstacle_z = fp.ceiling_z + mp.resolution;
    clear_with_filtered_rays_ = p.getBool("clear_with_filtered_rays", true);
    max_cloud_age_ = p.getDouble("max_cloud_age", 0.5);
    tf_timeout_ = p.getDouble("tf_timeout", 0.1);
    marker_rate_ = p.getDouble("marker_rate", 2.0);
    p.finish();
    if (!(people_max_age_ > 0) || !std::isfinite(people_max_age_))
      throw std::invalid_argument("people_max_age must be finite and > 0");
    if (!(max_cloud_age_ > 0) || !(tf_timeout_ >= 0) || !(marker_rate_ >= 0) || !std::isfinite(max_cloud_age_) ||
        !std::isfinite(tf_timeout_) || !std::isfinite(marker_rate_))
      throw std::invalid_argument("max_cloud_age must be > 0, tf_timeout and marker_rate >= 0 (all finite)");
    if (odom_frame_.empty() || base_frame_.empty()) throw std::invalid_argument("odom_frame/base_frame empty");
    filter_ = std::make_unique<CloudFilter>(fp);  // validates, throws std::invalid_argument
    map_ = std::make_unique<ObstacleMap>(mp);

    pub_points_ = nh.advertise<sensor_msgs::PointCloud2>("obstacles/points", 2);
    pub_markers_ = nh.advertise<visualization_msgs::MarkerArray>("obstacles/markers", 1);
    pub_filtered_ = nh.advertise<sensor_msgs::PointCloud2>("obstacles/filtered_points", 1);
    pub_diag_ = nh.advertise<diagnostic_msgs::DiagnosticArray>("diagnostics", 5);
    sub_ = nh.subscribe("lidar/points", 1, &ObstacleMapNode::onCloud, this);
    if (mp.people_radius > 0) {
      for (const char* topic : {"perception/fisheye/persons", "perception/rgbd/persons"}) {
        const std::size_t k = people_.size();
        people_.emplace_back();
        people_subs_.push_back(nh.subscribe<hf_msgs::PersonArray>(
            topic, 2, [this, k](const hf_msgs::PersonArray::ConstPtr& m) { onPersons(k, m); }));
      }
    }
    diag_timer_ = nh.createTimer(ros::Duration(1.0), &ObstacleMapNode::publishDiagnostics, this);
    ROS_INFO("hf_obstacle_map: resolution %.2f m, radius %.1f m, body r %.2f+%.2f m h %.2f m, z band [%.2f, %.2f] m",
             mp.resolution, mp.map_radius, fp.footprint_radius, fp.body_margin, fp.body_height, fp.ground_z,
             fp.ceiling_z);
  }

 private:
  void reject(const std::string& reason, const std::string& detail) {
    ++rejected_[reason];
    last_problem_ = reason + (detail.empty() ? "" : ": " + detail);
    ROS_WARN_THROTTLE(2.0, "hf_obstacle_map: cloud rejected (%s)", last_problem_.c_str());
  }

  static bool hasFloatField(const sensor_msgs::PointCloud2& msg, const std::string& name) {
    for (const auto& f : msg.fields)
      if (f.name == name) return f.datatype == sensor_msgs::PointField::FLOAT32 && f.count == 1;
    return false;
  }

  void onCloud(const sensor_msgs::PointCloud2ConstPtr& msg) {
    try {
      processCloud(msg);
    } catch (const std::exception& e) {  // never die on bad input: report and keep running
      reject("internal error", e.what());
    }
  }

  void processCloud(const sensor_msgs::PointCloud2ConstPtr& msg) {
    ++received_;
    const ros::Time now = ros::Time::now();
    if (msg->header.frame_id.empty()) return reject("no frame_id", "");
    if (!hasFloatField(*msg, "x") || !hasFloatField(*msg, "y") || !hasFloatField(*msg, "z"))
      return reject("bad fields", "x, y, z must be FLOAT32");
    if (static_cast<std::size_t>(msg->row_step) * msg->height != msg->data.size() ||
        static_cast<std::size_t>(msg->point_step) * msg->width > msg->row_step)
      return reject("malformed cloud", "data size does not match width/height/point_step/row_step");
    if (msg->width * msg->height == 0) return reject("empty cloud", "0 points");
    if (msg->header.stamp.isZero()) return reject("no stamp", "header.stamp is 0");
    if (!now.isZero()) {
      const double age = (now - msg->header.stamp).toSec();
      if (age > max_cloud_age_) {
        std::ostringstream s;
        s << age << " s old > max_cloud_age " << max_cloud_age_ << " s";
        return reject("too old", s.str());
      }
      if (age < -max_cloud_age_) return reject("stamp in the future", std::to_string(-age) + " s ahead");
    }
    Eigen::Isometry3d base_T_sensor, odom_T_base;
    try {
      base_T_sensor = tf2::transformToEigen(tf_buffer_.lookupTransform(
          base_frame_, msg->header.frame_id, msg->header.stamp, ros::Duration(tf_timeout_)));
      odom_T_base = tf2::transformToEigen(
          tf_buffer_.lookupTransform(odom_frame_, base_frame_, msg->header.stamp, ros::Duration(tf_timeout_)));
    } catch (const tf2::TransformException& e) {
      const bool unknown = !tf_buffer_._frameExists(msg->header.frame_id);
      return reject(unknown ? "unknown frame" : "tf unavailable",
                    unknown ? "'" + msg->header.frame_id + "' is not in tf" : e.what());
    }

    Cloud raw;
    pcl::fromROSMsg(*msg, raw);
    Cloud obstacles, clearing;
    const FilterStats fs =
        filter_->apply(raw, base_T_sensor.cast<float>(), obstacles, clear_with_filtered_rays_ ? &clearing : nullptr);
    last_filter_ = fs;
    if (fs.non_finite == fs.input) return reject("no finite points", fs.summary());

    if (pub_filtered_.getNumSubscribers() > 0) {
      sensor_msgs::PointCloud2 out;
      pcl::toROSMsg(obstacles, out);
      out.header.stamp = msg->header.stamp;
      out.header.frame_id = base_frame_;
      pub_filtered_.publish(out);
    }
    const Eigen::Affine3f T(odom_T_base.cast<float>().matrix());
    pcl::transformPointCloud(obstacles, obstacles, T);
    if (clear_with_filtered_rays_) pcl::transformPointCloud(clearing, clearing, T);
    const Eigen::Vector3f origin = (odom_T_base * base_T_sensor).translation().cast<float>();
    const Eigen::Vector2f robot_xy = odom_T_base.translation().head<2>().cast<float>();
    const std::vector<Eigen::Vector2f> people = freshPeople(msg->header.stamp);
    last_people_ = people.size();
    last_update_ = map_->update(obstacles, clear_with_filtered_rays_ ? &clearing : nullptr, origin, robot_xy,
                                msg->header.stamp.toSec(), &people);
    ++accepted_;
    last_accepted_ = now.isZero() ? msg->header.stamp : now;
    last_problem_.clear();

    publishObstacles(msg->header.stamp);
    if (marker_rate_ > 0 && (last_markers_.isZero() || (now - last_markers_).toSec() >= 1.0 / marker_rate_ ||
                             now < last_markers_)) {
      publishMarkers(msg->header.stamp);
      last_markers_ = now;
    }
  }

  // Detected people (torso centres, camera frame) -> odom xy at the image stamp.
  struct PeopleSet {
    ros::Time stamp;
    std::vector<Eigen::Vector2f> centres;
  };
  void onPersons(std::size_t k, const hf_msgs::PersonArray::ConstPtr& m) {
    if (m->header.stamp.isZero() || m->header.frame_id.empty()) {
      ++people_rejected_;
      return;
    }
    std::vector<Eigen::Vector2f> c;
    bool any = false;
    for (const auto& p : m->persons)
      any = any || (std::isfinite(p.position.x) && std::isfinite(p.position.y) && std::isfinite(p.position.z));
    if (any) {
      Eigen::Isometry3d T;
      try {
        T = tf2::transformToEigen(tf_buffer_.lookupTransform(odom_frame_, m->header.frame_id, m->header.stamp,
                                                             ros::Duration(tf_timeout_)));
      } catch (const tf2::TransformException& e) {
        ++people_rejected_;
        ROS_WARN_THROTTLE(5.0, "hf_obstacle_map: persons in '%s' not transformed: %s", m->header.frame_id.c_str(),
                          e.what());
        return;
      }
      for (const auto& p : m->persons) {
        if (!std::isfinite(p.position.x) || !std::isfinite(p.position.y) || !std::isfinite(p.position.z)) continue;
        const Eigen::Vector3d o = T * Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
        c.emplace_back(static_cast<float>(o.x()), static_cast<float>(o.y()));
      }
    }
    people_[k].stamp = m->header.stamp;
    people_[k].centres.swap(c);
  }
  // The people of every camera whose last frame is within people_max_age of the cloud.
  std::vector<Eigen::Vector2f> freshPeople(const ros::Time& cloud_stamp) const {
    std::vector<Eigen::Vector2f> all;
    for (const auto& ps : people_)
      if (!ps.stamp.isZero() && std::fabs((cloud_stamp - ps.stamp).toSec()) <= people_max_age_)
        all.insert(all.end(), ps.centres.begin(), ps.centres.end());
    return all;
  }

  void publishObstacles(const ros::Time& stamp) {
    const auto cells = map_->obstacles2d();
    last_obstacles_ = cells.size();
    sensor_msgs::PointCloud2 out;
    out.header.stamp = stamp;
    out.header.frame_id = odom_frame_;
    sensor_msgs::PointCloud2Modifier mod(out);
    mod.setPointCloud2FieldsByString(1, "xyz");
    mod.resize(cells.size());
    sensor_msgs::PointCloud2Iterator<float> x(out, "x"), y(out, "y"), z(out, "z");
    for (const auto& c : cells) {
      *x = c.x(); *y = c.y(); *z = 0.f;
      ++x; ++y; ++z;
    }
    out.is_dense = true;
    pub_points_.publish(out);
  }

  void publishMarkers(const ros::Time& stamp) {
    if (pub_markers_.getNumSubscribers() == 0) return;
    visualization_msgs::MarkerArray arr;
    visualization_msgs::Marker m;
    m.header.stamp = stamp;
    m.header.frame_id = odom_frame_;
    m.ns = "occupied_voxels";
    m.id = 0;
    m.type = visualization_msgs::Marker::CUBE_LIST;
    m.action = visualization_msgs::Marker::ADD;
    m.pose.orientation.w = 1.0;
    const double res = map_->params().resolution;
    m.scale.x = m.scale.y = m.scale.z = res;
    m.color.a = 1.0;
    const double z0 = map_->params().min_obstacle_z, z1 = map_->params().max_obstacle_z;
    for (const auto& v : map_->occupiedVoxels()) {
      geometry_msgs::Point p;
      p.x = v.x(); p.y = v.y(); p.z = v.z();
      m.points.push_back(p);
      std_msgs::ColorRGBA c;  // colour by height: blue (low) -> red (high)
      const double h = std::min(1.0, std::max(0.0, (v.z() - z0) / (z1 - z0)));
      c.r = h; c.g = 0.3; c.b = 1.0 - h; c.a = 0.9;
      m.colors.push_back(c);
    }
    arr.markers.push_back(m);
    pub_markers_.publish(arr);
  }

  void publishDiagnostics(const ros::TimerEvent&) {
    diagnostic_msgs::DiagnosticArray arr;
    arr.header.stamp = ros::Time::now();
    diagnostic_msgs::DiagnosticStatus st;
    st.name = ros::this_node::getName() + ": obstacle map";
    st.hardware_id = "lidar";
    const double since = last_accepted_.isZero() ? -1.0 : (ros::Time::now() - last_accepted_).toSec();
    if (accepted_ == 0) {
      st.level = diagnostic_msgs::DiagnosticStatus::ERROR;
      st.message = received_ == 0 ? "no cloud received on lidar/points" : "no cloud accepted: " + last_problem_;
    } else if (since > 2.0) {
      st.level = diagnostic_msgs::DiagnosticStatus::ERROR;
      st.message = "no accepted cloud for " + std::to_string(since) + " s" +
                   (last_problem_.empty() ? "" : " (" + last_problem_ + ")");
    } else if (!last_problem_.empty()) {
      st.level = diagnostic_msgs::DiagnosticStatus::WARN;
      st.message = "last cloud rejected: " + last_problem_;
    } else {
      st.level = diagnostic_msgs::DiagnosticStatus::OK;
      st.message = "ok";
    }
    auto kv = [&st](const std::string& k, const std::string& v) {
      diagnostic_msgs::KeyValue x;
      x.key = k; x.value = v;
      st.values.push_back(x);
    };
    kv("clouds received", std::to_string(received_));
    kv("clouds accepted", std::to_string(accepted_));
    for (const auto& r : rejected_) kv("rejected: " + r.first, std::to_string(r.second));
    kv("seconds since accepted cloud", std::to_string(since));
    kv("last filter", last_filter_.summary());
    kv("last insert ms", std::to_string(last_update_.insert_ms));
    kv("obstacle cells (2D)", std::to_string(last_obstacles_));
    kv("octree leaves", std::to_string(map_->numLeaves()));
    if (!people_.empty()) {
      kv("people (last cloud)", std::to_string(last_people_));
      kv("dynamic voxels", std::to_string(map_->numDynamic()));
      kv("decayed voxels (last cloud)", std::to_string(last_update_.decayed));
      kv("persons messages rejected", std::to_string(people_rejected_));
    }
    arr.status.push_back(st);
    pub_diag_.publish(arr);
  }

  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  std::unique_ptr<CloudFilter> filter_;
  std::unique_ptr<ObstacleMap> map_;
  std::string odom_frame_, base_frame_;
  bool clear_with_filtered_rays_ = true;
  double max_cloud_age_ = 0.5, tf_timeout_ = 0.1, marker_rate_ = 2.0, people_max_age_ = 0.5;
  std::vector<ros::Subscriber> people_subs_;
  std::vector<PeopleSet> people_;
  std::size_t last_people_ = 0, people_rejected_ = 0;
  ros::Publisher pub_points_, pub_markers_, pub_filtered_, pub_diag_;
  ros::Subscriber sub_;
  ros::Timer diag_timer_;
  ros::Time last_markers_, last_accepted_;
  std::size_t received_ = 0, accepted_ = 0, last_obstacles_ = 0;
  std::map<std::string, std::size_t> rejected_;
  std::string last_problem_;
  FilterStats last_filter_;
  UpdateStats last_update_;
};

}  // namespace hf_obstacle_map

int main(int argc, char** argv) {
  ros::init(argc, argv, "obstacle_map");
  ros::NodeHandle nh, pnh("~");
  try {
    hf_obstacle_map::ObstacleMapNode node(nh, pnh);
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL("hf_obstacle_map: %s", e.what());
    return 1;
  }
  return 0;
}
