#include "hf_obstacle_map/people_frames.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace hf_obstacle_map {

std::vector<Eigen::Vector2d> toMapXY(const std::vector<Eigen::Vector3d>& camera_points,
                                     const Eigen::Isometry3d& map_T_camera) {
  std::vector<Eigen::Vector2d> out;
  out.reserve(camera_points.size());
  for (const auto& p : camera_points) {
    if (!p.allFinite()) continue;
    out.push_back((map_T_camera * p).head<2>());
  }
  return out;
}

void PeopleFrames::set(std::size_t camera, double stamp, std::vector<Eigen::Vector2d> centres) {
  if (camera >= frames_.size())
    throw std::out_of_range("PeopleFrames: camera " + std::to_string(camera) + " of " +
                            std::to_string(frames_.size()));
  frames_[camera].stamp = stamp;
  frames_[camera].centres.swap(centres);
}

PeopleFrames::Fresh PeopleFrames::collect(double t, double max_before, double max_after) const {
  Fresh f;
  for (const auto& fr : frames_) {
    if (!(fr.stamp >= t - max_before && fr.stamp <= t + max_after)) continue;  // NaN: no frame yet
    f.centres.insert(f.centres.end(), fr.centres.begin(), fr.centres.end());
    f.oldest_stamp = f.frames == 0 ? fr.stamp : std::min(f.oldest_stamp, fr.stamp);
    ++f.frames;
  }
  return f;
}

}  // namespace hf_obstacle_map
