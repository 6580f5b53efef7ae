// The obstacle points the planner sees (odom) and their distance grid, anchored in odom.
#pragma once

#include <cstdint>
#include <vector>

#include "hf_local_planner/distance_grid.h"
#include "hf_local_planner/params.h"
#include "hf_local_planner/types.h"

namespace hf_local_planner {

class LocalObstacles {
 public:
  // half_size: half side of the distance grid (it must cover every rollout and the navigation grid).
  LocalObstacles(const PlannerParams& params, double half_size) : p_(params), half_(half_size) {}

  // Points in odom (z ignored); non-finite ones are dropped (counted). Empty = free space.
  void set(const std::vector<Point2>& pts, double stamp);
  void set(const double* xy, size_t n, size_t stride, double stamp);
  void clear();  // back to "no data" (stale)

  const std::vector<Point2>& points() const { return points_; }
  double stamp() const { return stamp_; }
  bool valid() const { return valid_; }
  size_t dropped() const { return dropped_; }
  size_t size() const { return points_.size(); }
  // Data within obstacle_timeout of now.
  bool fresh(double now) const;

  // Rebuild the distance grid when the points changed or (cx, cy) moved nav_recenter from the grid's
  // anchor (no-op otherwise): the grid stays put while the robot descends the navigation function.
  void prepareGrid(double cx, double cy);
  const DistanceGrid& grid() const { return grid_; }
  double anchorX() const { return ax_; }
  double anchorY() const { return ay_; }
  double halfSize() const { return half_; }
  uint64_t gridBuilds() const { return grid_builds_; }  // changes whenever the grid does

 private:
  void commit(double stamp);
  const PlannerParams& p_;
  double half_;
  std::vector<Point2> points_, incoming_;
  double stamp_ = kNever;
  bool valid_ = false;
  size_t dropped_ = 0;
  DistanceGrid grid_;
  uint64_t version_ = 0, grid_version_ = 0, grid_builds_ = 0;
  bool grid_built_ = false;
  double ax_ = 0, ay_ = 0;
};

}  // namespace hf_local_planner
