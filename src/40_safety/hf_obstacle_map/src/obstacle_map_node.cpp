// obstacle_map_node: thin ROS wrapper around hf_obstacle_map::CloudFilter + ObstacleMap.
//   lidar/points (PointCloud2, sensor frame) -> obstacles/points (PointCloud2 odom, z = 0),
//   obstacles/markers (MarkerArray), obstacles/filtered_points (base_link, only when subscribed), diagnostics.
//   perception/{fisheye,rgbd}/persons (hf_msgs/PersonArray, when people_radius > 0): voxels hit near a detected
//   person decay when no longer hit (ObstacleMap).
// Every input is subscribed through Checked<M>: a frame that does not deserialize is counted and reported with
// the others rejected; the lidar's arrival rate is checked against expected_cloud_rate (RateMonitor).
// Parameters: node_params.h (one declaration each); `obstacle_map_node --print-params` prints the docs table.
#include <diagnostic_updater/DiagnosticStatusWrapper.h>
#include <cmath>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <diagnostic_msgs/DiagnosticArray.h>
#include <hf_param_check/ros_params.h>
#include <pcl/common/transforms.h>
#include <pcl_conversions/pcl_conversions.h>
#include <ros/ros.h>
#include <tf2_ros/transform_listener.h>

#include "hf_obstacle_map/checked_message.h"
#include "hf_obstacle_map/node_params.h"
#include "hf_obstacle_map/obstacle_map.h"
#include "hf_obstacle_map/people_frames.h"
#include "hf_obstacle_map/rate_monitor.h"
#include "hf_obstacle_map/ros_adapters.h"

namespace hf_obstacle_map {

class ObstacleMapNode {
 public:
  ObstacleMapNode(ros::NodeHandle& nh, const ros::NodeHandle& pnh)
      : p_(withDerivedBands(hf_param_check::loadPrivate(nodeDeclarations(), pnh))),
        tf_listener_(tf_buffer_),
        filter_(p_.filter),
        map_(p_.map),
        cloud_rate_(p_.expected_cloud_rate) {
    pub_points_ = nh.advertise<sensor_msgs::PointCloud2>("obstacles/points", 2);
    pub_markers_ = nh.advertise<visualization_msgs::MarkerArray>("obstacles/markers", 1);
    pub_filtered_ = nh.advertise<sensor_msgs::PointCloud2>("obstacles/filtered_points", 1);
    pub_diag_ = nh.advertise<diagnostic_msgs::DiagnosticArray>("diagnostics", 5);
    sub_ = nh.subscribe<Checked<sensor_msgs::PointCloud2>>("lidar/points", 1, &ObstacleMapNode::onCloud, this);
    if (p_.map.people_radius > 0) {
      const char* topics[] = {"perception/fisheye/persons", "perception/rgbd/persons"};
      people_ = PeopleFrames(2);
      for (std::size_t k = 0; k < 2; ++k)
        people_subs_.push_back(nh.subscribe<Checked<hf_msgs::PersonArray>>(
            topics[k], 2, [this, k, topic = std::string(topics[k])](const Checked<hf_msgs::PersonArray>::ConstPtr& m) {
              if (!m->error.empty()) return rejectPersons(malformedReason(topic, *m));
              onPersons(k, m->msg);
            }));
    }
    diag_timer_ = nh.createTimer(ros::Duration(1.0), &ObstacleMapNode::publishDiagnostics, this);
    ROS_INFO("hf_obstacle_map: resolution %.2f m, radius %.1f m, body r %.2f+%.2f m h %.2f m, z band [%.2f, %.2f] m",
             p_.map.resolution, p_.map.map_radius, p_.filter.footprint_radius, p_.filter.body_margin,
             p_.filter.body_height, p_.filter.ground_z, p_.filter.ceiling_z);
  }

 private:
  void reject(const std::string& reason, const std::string& detail) {
    ++rejected_[reason];
    ++rejected_total_;
    last_problem_ = last_rejection_ = reason + (detail.empty() ? "" : ": " + detail);
    ROS_WARN_THROTTLE(2.0, "hf_obstacle_map: cloud rejected (%s)", last_problem_.c_str());
  }

  void rejectPersons(const std::string& why) {
    ++people_rejected_;
    last_people_rejection_ = why;
    ROS_WARN_THROTTLE(5.0, "hf_obstacle_map: %s", why.c_str());
  }

  void onCloud(const Checked<sensor_msgs::PointCloud2>::ConstPtr& msg) {
    ++received_;
    cloud_rate_.tick(ros::Time::now().toSec());
    if (!msg->error.empty()) return reject("malformed message", malformedReason(sub_.getTopic(), *msg));
    try {
      processCloud(msg->msg);
    } catch (const std::exception& e) {  // never die on bad input: report and keep running
      reject("internal error", e.what());
    }
  }

  // Why the cloud's stamp is not usable now (ok() = usable).
  CloudCheck checkStamp(const ros::Time& stamp, const ros::Time& now) const {
    if (stamp.isZero()) return {"no stamp", "header.stamp is 0"};
    const double age = now.isZero() ? 0.0 : (now - stamp).toSec();
    if (age > p_.max_cloud_age)
      return {"too old", std::to_string(age) + " s old > max_cloud_age " + std::to_string(p_.max_cloud_age) + " s"};
    if (age < -p_.max_cloud_age) return {"stamp in the future", std::to_string(-age) + " s ahead"};
    return {};
  }

  void processCloud(const sensor_msgs::PointCloud2& msg) {
    const ros::Time now = ros::Time::now();
    if (msg.header.frame_id.empty()) return reject("no frame_id", "");
    CloudCheck check = checkCloud(msg);
    if (check.ok()) check = checkStamp(msg.header.stamp, now);
    if (!check.ok()) return reject(check.reason, check.detail);
    Eigen::Isometry3d base_T_sensor, odom_T_base;
    try {
      base_T_sensor = lookupIsometry(tf_buffer_, p_.base_frame, msg.header.frame_id, msg.header.stamp, p_.tf_timeout);
      odom_T_base = lookupIsometry(tf_buffer_, p_.odom_frame, p_.base_frame, msg.header.stamp, p_.tf_timeout);
    } catch (const tf2::TransformException& e) {
      const bool unknown = !tf_buffer_._frameExists(msg.header.frame_id);
      return reject(unknown ? "unknown frame" : "tf unavailable",
                    unknown ? "'" + msg.header.frame_id + "' is not in tf" : e.what());
    }
    Cloud raw, obstacles, clearing;
    pcl::fromROSMsg(msg, raw);
    Cloud* clear = p_.clear_with_filtered_rays ? &clearing : nullptr;
    last_filter_ = filter_.apply(raw, base_T_sensor.cast<float>(), obstacles, clear);
    if (last_filter_.non_finite == last_filter_.input) return reject("no finite points", last_filter_.summary());
    if (pub_filtered_.getNumSubscribers() > 0) {
      sensor_msgs::PointCloud2 out;
      pcl::toROSMsg(obstacles, out);
      out.header.stamp = msg.header.stamp;
      out.header.frame_id = p_.base_frame;
      pub_filtered_.publish(out);
    }
    const Eigen::Affine3f T(odom_T_base.cast<float>().matrix());
    pcl::transformPointCloud(obstacles, obstacles, T);
    if (clear) pcl::transformPointCloud(clearing, clearing, T);
    const Eigen::Vector3f origin = (odom_T_base * base_T_sensor).translation().cast<float>();
    const Eigen::Vector2f robot_xy = odom_T_base.translation().head<2>().cast<float>();
    const std::vector<Eigen::Vector2f> people = freshPeople(msg.header.stamp.toSec());
    last_people_ = people.size();
    last_update_ = map_.update(obstacles, clear, origin, robot_xy, msg.header.stamp.toSec(), &people);
    ++accepted_;
    last_accepted_ = now.isZero() ? msg.header.stamp : now;
    last_problem_.clear();
    publishOutputs(msg.header.stamp, now);
  }

  void publishOutputs(const ros::Time& stamp, const ros::Time& now) {
    const auto cells = map_.obstacles2d();
    last_obstacles_ = cells.size();
    pub_points_.publish(floorCellsMsg(cells, p_.odom_frame, stamp));
    const bool due = last_markers_.isZero() || now < last_markers_ ||
                     (now - last_markers_).toSec() >= 1.0 / p_.marker_rate;
    if (p_.marker_rate > 0 && due) {
      if (pub_markers_.getNumSubscribers() > 0)
        pub_markers_.publish(voxelMarkers(map_.occupiedVoxels(), p_.map.resolution, p_.map.min_obstacle_z,
                                          p_.map.max_obstacle_z, "occupied_voxels", p_.odom_frame, stamp));
      last_markers_ = now;
    }
  }

  // Detected people (torso centres, camera frame) -> odom xy at the image stamp.
  void onPersons(std::size_t k, const hf_msgs::PersonArray& m) {
    std::vector<Eigen::Vector2d> centres;
    std::string error;
    if (!personsToMap(m, tf_buffer_, p_.odom_frame, p_.tf_timeout, 0.0, &centres, &error))
      return rejectPersons(error);
    people_.set(k, m.header.stamp.toSec(), std::move(centres));
  }
  // The people of every camera whose last frame is within people_max_age of the cloud.
  std::vector<Eigen::Vector2f> freshPeople(double cloud_stamp) const {
    const auto fresh = people_.collect(cloud_stamp, p_.people_max_age, p_.people_max_age);
    std::vector<Eigen::Vector2f> out;
    for (const auto& c : fresh.centres) out.push_back(c.cast<float>());
    return out;
  }

  void publishDiagnostics(const ros::TimerEvent&) {
    diagnostic_msgs::DiagnosticArray arr;
    arr.header.stamp = ros::Time::now();
    diagnostic_updater::DiagnosticStatusWrapper st;
    st.name = ros::this_node::getName() + ": obstacle map";
    st.hardware_id = "lidar";
    const double since = last_accepted_.isZero() ? -1.0 : (ros::Time::now() - last_accepted_).toSec();
    using S = diagnostic_msgs::DiagnosticStatus;
    // what went wrong since the last report: a low input rate, rejected clouds or persons messages
    std::vector<std::string> problems;
    const std::string rate = cloud_rate_.problem(sub_.getTopic(), ros::Time::now().toSec());
    if (!rate.empty()) problems.push_back("input rate low: " + rate);
    if (rejected_total_ > reported_rejected_)
      problems.push_back(std::to_string(rejected_total_ - reported_rejected_) +
                         " clouds rejected since the last report (last: " + last_rejection_ + ")");
    if (people_rejected_ > reported_people_rejected_)
      problems.push_back(std::to_string(people_rejected_ - reported_people_rejected_) +
                         " persons messages rejected since the last report (last: " + last_people_rejection_ + ")");
    reported_rejected_ = rejected_total_;
    reported_people_rejected_ = people_rejected_;
    if (accepted_ == 0 || since > 2.0) {
      st.level = S::ERROR;
      st.message = accepted_ == 0 ? (received_ == 0 ? "no cloud received on lidar/points"
                                                     : "no cloud accepted: " + last_problem_)
                                  : "no accepted cloud for " + std::to_string(since) + " s" +
                                        (last_problem_.empty() ? "" : " (" + last_problem_ + ")");
    } else {
      st.level = last_problem_.empty() && problems.empty() ? S::OK : S::WARN;
      st.message = last_problem_.empty() ? "ok" : "last cloud rejected: " + last_problem_;
    }
    for (const auto& p : problems) st.message += "; " + p;
    st.add("clouds received", std::to_string(received_));
    st.add("clouds accepted", std::to_string(accepted_));
    const double hz = cloud_rate_.rate(ros::Time::now().toSec());
    st.add("cloud rate (Hz, last 2 s)", std::isfinite(hz) ? std::to_string(hz) : std::string("not measured yet"));
    st.add("expected cloud rate (Hz)", cloud_rate_.expected() > 0 ? std::to_string(cloud_rate_.expected())
                                                                    : std::string("not checked"));
    for (const auto& r : rejected_) st.add("rejected: " + r.first, std::to_string(r.second));
    st.add("seconds since accepted cloud", std::to_string(since));
    st.add("last filter", last_filter_.summary());
    st.add("last insert ms", std::to_string(last_update_.insert_ms));
    st.add("obstacle cells (2D)", std::to_string(last_obstacles_));
    st.add("octree leaves", std::to_string(map_.numLeaves()));
    if (people_.size() > 0) {
      st.add("people (last cloud)", std::to_string(last_people_));
      st.add("dynamic voxels", std::to_string(map_.numDynamic()));
      st.add("decayed voxels (last cloud)", std::to_string(last_update_.decayed));
      st.add("persons messages rejected", std::to_string(people_rejected_));
      if (!last_people_rejection_.empty()) st.add("last persons rejection", last_people_rejection_);
    }
    arr.status.push_back(st);
    pub_diag_.publish(arr);
  }

  const NodeParams p_;
  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  CloudFilter filter_;
  ObstacleMap map_;
  PeopleFrames people_;
  std::vector<ros::Subscriber> people_subs_;
  std::size_t last_people_ = 0, people_rejected_ = 0;
  ros::Publisher pub_points_, pub_markers_, pub_filtered_, pub_diag_;
  ros::Subscriber sub_;
  ros::Timer diag_timer_;
  ros::Time last_markers_, last_accepted_;
  std::size_t received_ = 0, accepted_ = 0, last_obstacles_ = 0;
  std::map<std::string, std::size_t> rejected_;
  std::size_t rejected_total_ = 0, reported_rejected_ = 0, reported_people_rejected_ = 0;
  std::string last_problem_;                          // of the last cloud; cleared by an accepted one
  std::string last_rejection_, last_people_rejection_;  // kept for the report
  RateMonitor cloud_rate_;
  FilterStats last_filter_;
  UpdateStats last_update_;
};

}  // namespace hf_obstacle_map

int main(int argc, char** argv) {
  return hf_param_check::runNode<hf_obstacle_map::ObstacleMapNode>(argc, argv, "obstacle_map",
                                                                   hf_obstacle_map::nodeDeclarations(),
                                                                   "obstacle_map_node");
}
