// Navigation function toward a goal: Dijkstra (Dial's buckets) over a local grid that shares the anchor of
// the obstacles' distance grid. Cells inside the inflated footprint are traversable only at a high
// penalty, cells near obstacles cost more (a buffer beyond the margin where there is room), cells only
// people block cost nav_people_cost; a goal outside the grid is reached through the grid border.
#pragma once

#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "hf_local_planner/local_obstacles.h"
#include "hf_local_planner/params.h"
#include "hf_local_planner/people_free_grid.h"

namespace hf_local_planner {

class NavigationFunction {
 public:
  explicit NavigationFunction(const PlannerParams& params) : p_(params), res_(params.nav_resolution) {}

  // (Re)build toward (gx, gy) over `obstacles`' grid (call LocalObstacles::prepareGrid first); with
  // people_free, the cells only people block stay passable. Rebuilt only when the distance grid was
  // rebuilt, the people set aside changed or the goal moved by half a cell.
  void build(double gx, double gy, const LocalObstacles& obstacles, const PeopleFreeGrid* people_free);
  double value(double x, double y) const;  // m of path to the goal (interpolated)
  // The point `lookahead` m down the path from (x, y).
  Point2 carrot(double x, double y, double lookahead) const;
  // The goal cell is blocked: the path ends at the free cells near it.
  bool snapped() const { return snapped_; }

 private:
  void fillCosts(const DistanceGrid& grid, const DistanceGrid* people_free);
  std::vector<std::pair<int, double>> seeds(double gx, double gy, bool* snapped) const;
  void propagate(const std::vector<std::pair<int, double>>& seeds);
  double centreDistance(double gx, double gy, int ix, int iy) const;

  const PlannerParams& p_;
  int n_ = 0;
  double res_, ox_ = 0, oy_ = 0;
  bool snapped_ = false;
  double gx_ = 0, gy_ = 0;
  uint64_t builds_ = 0, people_version_ = ~0ull;  // grid builds / people set aside it was built on
  std::vector<double> h_;
  double offset_ = 0;
  std::vector<std::vector<std::pair<int, double>>> buckets_;
  std::vector<unsigned char> blocked_;
  std::vector<float> cost_;
};

// Distance to the goal as the critics measure it: along the navigation function when one is active,
// straight otherwise.
class GoalDistance {
 public:
  GoalDistance(const Request& goal, const NavigationFunction* nav) : gx_(goal.x), gy_(goal.y), nav_(nav) {}
  double operator()(double x, double y) const { return nav_ ? nav_->value(x, y) : std::hypot(gx_ - x, gy_ - y); }

 private:
  double gx_, gy_;
  const NavigationFunction* nav_;
};

// inline: once per rollout sample in goal mode
inline double NavigationFunction::value(double x, double y) const {
  if (n_ == 0) return 0;
  const double fx = clamp((x - ox_) / res_ - 0.5, 0.0, n_ - 1.0);
  const double fy = clamp((y - oy_) / res_ - 0.5, 0.0, n_ - 1.0);
  const int ix = std::min(static_cast<int>(fx), n_ - 2), iy = std::min(static_cast<int>(fy), n_ - 2);
  const double ax = fx - ix, ay = fy - iy;
  auto h = [&](int i, int j) { return h_[static_cast<size_t>(j) * n_ + i]; };
  return offset_ + (1 - ay) * ((1 - ax) * h(ix, iy) + ax * h(ix + 1, iy)) +
         ay * ((1 - ax) * h(ix, iy + 1) + ax * h(ix + 1, iy + 1));
}

}  // namespace hf_local_planner
