// servo_node: thin ROS wrapper around hf_visual_servo::VisualServo.
//   tracking/target (hf_msgs/TargetState) + fisheye/camera_info + rgbd/rgb/camera_info
//   -> visual_servo/cmd_request (geometry_msgs/Twist), only while state == TRACKING and the box is usable.
// Parameters: params.h (declared once); the live ones through dynamic_reconfigure (cfg/ServoGains.cfg).
// `servo_node --print-params` prints the docs table.
#include <diagnostic_updater/DiagnosticStatusWrapper.h>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/Twist.h>
#include <hf_msgs/TargetState.h>
#include <hf_param_check/dynamic_params.h>
#include <hf_param_check/ros_params.h>
#include <hf_visual_servo/ServoGainsConfig.h>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_ros/transform_listener.h>

#include "hf_visual_servo/params.h"
#include "hf_visual_servo/visual_servo.h"

namespace hf_visual_servo {

class ServoNode {
 public:
  ServoNode(ros::NodeHandle& nh, const ros::NodeHandle& pnh)
      : p_(hf_param_check::loadPrivate(nodeDeclarations(), pnh)), tf_listener_(tf_buffer_), servo_(p_.servo) {
    dyn_ = std::make_unique<Dynamic>(nodeDeclarations(), pnh, p_, [this](const NodeParams& p) {
      servo_.setParams(p.servo);  // the table validated it: setParams cannot throw here
      p_ = p;
    });
    pub_cmd_ = nh.advertise<geometry_msgs::Twist>("visual_servo/cmd_request", 5);
    pub_diag_ = nh.advertise<diagnostic_msgs::DiagnosticArray>("diagnostics", 5);
    sub_target_ = nh.subscribe("tracking/target", 5, &ServoNode::onTarget, this);
    sub_fisheye_ = nh.subscribe<sensor_msgs::CameraInfo>(
        "fisheye/camera_info", 1, [this](const sensor_msgs::CameraInfoConstPtr& m) { info_["fisheye"] = m; });
    sub_rgbd_ = nh.subscribe<sensor_msgs::CameraInfo>(
        "rgbd/rgb/camera_info", 1, [this](const sensor_msgs::CameraInfoConstPtr& m) { info_["rgbd"] = m; });
    diag_timer_ = nh.createTimer(ros::Duration(1.0), &ServoNode::publishDiagnostics, this);
  }

 private:
  void skip(const std::string& reason, bool warn) {
    ++skipped_[reason];
    last_problem_ = reason;
    if (warn) ROS_WARN_THROTTLE(2.0, "hf_visual_servo: no command (%s)", reason.c_str());
  }

  Eigen::Isometry3d cameraToBase(const std::string& frame) {
    auto it = camera_pose_.find(frame);
    if (it != camera_pose_.end()) return it->second;  // static mount: looked up once
    try {
      const auto t = tf_buffer_.lookupTransform(p_.base_frame, frame, ros::Time(0), ros::Duration(p_.tf_timeout));
      const Eigen::Isometry3d T = tf2::transformToEigen(t);
      camera_pose_[frame] = T;
      return T;
    } catch (const tf2::TransformException& e) {
      ROS_WARN_THROTTLE(5.0, "hf_visual_servo: no tf %s <- %s (%s); using camera_xyz/camera_rpy", p_.base_frame.c_str(),
                        frame.c_str(), e.what());
      return servo_.params().defaultCameraToBase();
    }
  }

  void onTarget(const hf_msgs::TargetStateConstPtr& msg) {
    try {
      process(*msg);
    } catch (const std::exception& e) {  // bad camera_info etc.: report, never die
      skip(std::string("error: ") + e.what(), true);
    }
  }

  void process(const hf_msgs::TargetState& msg) {
    ++received_;
    if (msg.state != hf_msgs::TargetState::TRACKING) return skip("target not TRACKING", false);
    auto it = info_.find(msg.camera);
    if (msg.camera != "fisheye" && msg.camera != "rgbd") return skip("unknown camera '" + msg.camera + "'", true);
    if (it == info_.end() || !it->second) return skip("no camera_info for " + msg.camera + " yet", true);
    const sensor_msgs::CameraInfo& info = *it->second;
    const ros::Time now = ros::Time::now();
    if (p_.max_target_age > 0 && !now.isZero() && !msg.header.stamp.isZero() &&
        (now - msg.header.stamp).toSec() > p_.max_target_age)
      return skip("stale target (older than max_target_age)", true);
    int iw = static_cast<int>(msg.image_width), ih = static_cast<int>(msg.image_height);
    if (iw == 0 || ih == 0) {
      iw = static_cast<int>(info.width);
      ih = static_cast<int>(info.height);
    } else if (info.width != 0 && info.height != 0 && (info.width != msg.image_width || info.height != msg.image_height)) {
      return skip("image size of the target differs from camera_info (binned/rescaled?)", true);
    }
    const CameraModel cam(info.distortion_model, info.K[0], info.K[4], info.K[2], info.K[5],
                          std::vector<double>(info.D.begin(), info.D.end()));
    const Eigen::Isometry3d T = cameraToBase(info.header.frame_id);
    const ServoResult r = servo_.compute(msg.bbox.x, msg.bbox.y, msg.bbox.width, msg.bbox.height, iw, ih, cam, &T);
    if (!r.ok) return skip(r.reason, true);
    geometry_msgs::Twist cmd;
    cmd.linear.x = r.v;
    cmd.angular.z = r.omega;
    pub_cmd_.publish(cmd);
    ++published_;
    last_ = r;
    last_problem_.clear();
  }

  void publishDiagnostics(const ros::TimerEvent&) {
    diagnostic_msgs::DiagnosticArray arr;
    arr.header.stamp = ros::Time::now();
    diagnostic_updater::DiagnosticStatusWrapper st;
    st.name = ros::this_node::getName() + ": visual servo";
    st.hardware_id = "none";
    const bool problem = !last_problem_.empty() && last_problem_ != "target not TRACKING";
    st.level = problem ? diagnostic_msgs::DiagnosticStatus::WARN : diagnostic_msgs::DiagnosticStatus::OK;
    st.message = last_problem_.empty() ? "ok" : last_problem_;
    st.add("targets received", std::to_string(received_));
    st.add("commands published", std::to_string(published_));
    for (const auto& s : skipped_) st.add("skipped: " + s.first, std::to_string(s.second));
    st.add("last v", std::to_string(last_.v));
    st.add("last omega", std::to_string(last_.omega));
    st.add("last bearing error (rad)", std::to_string(last_.error_bearing));
    st.add("last log height error", std::to_string(last_.error_height));
    st.add("fisheye camera_info", info_.count("fisheye") ? "yes" : "no");
    st.add("rgbd camera_info", info_.count("rgbd") ? "yes" : "no");
    arr.status.push_back(st);
    pub_diag_.publish(arr);
  }

  using Dynamic = hf_param_check::DynamicParams<NodeParams, ServoGainsConfig>;
  NodeParams p_;
  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  VisualServo servo_;
  std::unique_ptr<Dynamic> dyn_;
  ros::Publisher pub_cmd_, pub_diag_;
  ros::Subscriber sub_target_, sub_fisheye_, sub_rgbd_;
  ros::Timer diag_timer_;
  std::map<std::string, sensor_msgs::CameraInfoConstPtr> info_;
  std::map<std::string, Eigen::Isometry3d> camera_pose_;
  std::map<std::string, std::size_t> skipped_;
  std::size_t received_ = 0, published_ = 0;
  std::string last_problem_;
  ServoResult last_;
};

}  // namespace hf_visual_servo

int main(int argc, char** argv) {
  return hf_param_check::runNode<hf_visual_servo::ServoNode>(argc, argv, "visual_servo",
                                                             hf_visual_servo::nodeDeclarations(), "servo_node");
}
