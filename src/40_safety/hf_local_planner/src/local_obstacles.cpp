#include "hf_local_planner/local_obstacles.h"

#include <cmath>
#include <cstring>

namespace hf_local_planner {

void LocalObstacles::set(const std::vector<Point2>& pts, double stamp) {
  incoming_.clear();
  incoming_.reserve(pts.size());
  dropped_ = 0;
  for (const auto& q : pts) {
    if (std::isfinite(q.x) && std::isfinite(q.y)) incoming_.push_back(q);
    else ++dropped_;
  }
  commit(stamp);
}

void LocalObstacles::set(const double* xy, size_t n, size_t stride, double stamp) {
  incoming_.clear();
  incoming_.reserve(n);
  dropped_ = 0;
  for (size_t i = 0; i < n; ++i) {
    const double x = xy[i * stride], y = xy[i * stride + 1];
    if (std::isfinite(x) && std::isfinite(y)) incoming_.push_back({x, y});
    else ++dropped_;
  }
  commit(stamp);
}

void LocalObstacles::commit(double stamp) {
  // The same points again (a caller passing the latest scan every cycle): keep the grids.
  const bool same = valid_ && incoming_.size() == points_.size() &&
                    (incoming_.empty() ||
                     std::memcmp(incoming_.data(), points_.data(), incoming_.size() * sizeof(Point2)) == 0);
  if (!same) {
    points_.swap(incoming_);
    ++version_;
  }
  stamp_ = stamp;
  valid_ = std::isfinite(stamp);
}

void LocalObstacles::clear() {
  points_.clear();
  valid_ = false;
  stamp_ = kNever;
  ++version_;
}

bool LocalObstacles::fresh(double now) const {
  return valid_ && std::isfinite(now) && std::fabs(now - stamp_) <= p_.obstacle_timeout;
}

void LocalObstacles::prepareGrid(double cx, double cy) {
  const bool moved = !grid_built_ || std::hypot(cx - ax_, cy - ay_) > p_.nav_recenter;
  if (!moved && grid_version_ == version_) return;
  if (moved) {
    ax_ = cx;
    ay_ = cy;
  }
  grid_.build(ax_, ay_, half_, p_.grid_resolution, points_);
  grid_version_ = version_;
  grid_built_ = true;
  ++grid_builds_;
}

}  // namespace hf_local_planner
