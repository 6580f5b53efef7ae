// Robot-centred 2D Euclidean distance transform of obstacle points (ROS-free).
#pragma once

#include <cstddef>
#include <vector>

namespace hf_local_planner {

struct Point2 {
  double x, y;
};

class DistanceGrid {
 public:
  // Rasterise `pts` into a square grid of side 2*half_size centred at (cx, cy) with cell `res` and
  // compute the exact Euclidean distance transform between cell centres (Felzenszwalb & Huttenlocher).
  void build(double cx, double cy, double half_size, double res, const std::vector<Point2>& pts,
             bool with_buckets = true);

  // Lower bound of the distance from (x, y) to the nearest obstacle point: never over-estimates.
  // Error vs the exact value <= 2*sqrt(2)*res. Obstacles outside the grid are accounted for by the
  // distance to the grid border.
  double distance(double x, double y) const;

  // Exact distance from the segment (ax, ay)-(bx, by) to the nearest obstacle point, searched within
  // `limit` (returns `limit` when nothing is closer). Points outside the grid are accounted for by the
  // distance to the grid border (a lower bound).
  double segmentDistance(double ax, double ay, double bx, double by, double limit) const;

  // Exact (brute force) nearest distance, for tests.
  static double exactDistance(double x, double y, const std::vector<Point2>& pts);

  int size() const { return n_; }
  double resolution() const { return res_; }
  size_t occupiedCells() const { return occupied_; }

 private:
  int n_ = 0;
  double res_ = 0.05, ox_ = 0, oy_ = 0, half_diag_ = 0;
  size_t occupied_ = 0;
  std::vector<float> dist_;  // metres between cell centres, row-major [iy * n + ix]
  // coarse buckets of the points (CSR) for exact queries
  int nb_ = 0;
  double bres_ = 0.2;
  std::vector<int> bstart_;
  std::vector<Point2> bpts_;
  // scratch
  std::vector<float> sq_, f_, d_, z_;
  std::vector<int> v_;
};

}  // namespace hf_local_planner
