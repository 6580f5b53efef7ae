// Detected people for the obstacle consumers (ROS-free): person positions (torso centres, camera frame) ->
// xy in the map (odom) frame, kept per camera, and the centres of the frames fresh at a given time. Used by
// obstacle_map_node (people decay) and by hf_local_planner's node (people tracks); the ROS side (PersonArray,
// tf) is hf_obstacle_map/ros_adapters.h.
#pragma once

#include <cstddef>
#include <limits>
#include <vector>

#include <Eigen/Geometry>

namespace hf_obstacle_map {

// The finite points of `camera_points` mapped by map_T_camera, as map-frame xy.
std::vector<Eigen::Vector2d> toMapXY(const std::vector<Eigen::Vector3d>& camera_points,
                                     const Eigen::Isometry3d& map_T_camera);

class PeopleFrames {
 public:
  explicit PeopleFrames(std::size_t cameras = 0) : frames_(cameras) {}
  std::size_t size() const { return frames_.size(); }
  // Camera `camera`'s latest frame (stamp in s) with its people; a frame with nobody in it is news too.
  void set(std::size_t camera, double stamp, std::vector<Eigen::Vector2d> centres);

  struct Fresh {
    std::vector<Eigen::Vector2d> centres;
    double oldest_stamp = std::numeric_limits<double>::quiet_NaN();  // of the frames used
    std::size_t frames = 0;                                            // 0: no camera is fresh
  };
  // The people of every camera whose latest frame's stamp s has t - max_before <= s <= t + max_after
  // (a camera without a frame yet never counts).
  Fresh collect(double t, double max_before, double max_after) const;

 private:
  struct Frame {
    double stamp = std::numeric_limits<double>::quiet_NaN();
    std::vector<Eigen::Vector2d> centres;
  };
  std::vector<Frame> frames_;
};

}  // namespace hf_obstacle_map
