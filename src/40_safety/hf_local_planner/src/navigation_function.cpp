#include "hf_local_planner/navigation_function.h"

#include <algorithm>
#include <cmath>

namespace hf_local_planner {
namespace {
constexpr double kDiagonal = 1.41421356;  // length of a diagonal step in cells
constexpr float kBlockedCost = 20.0f;     // cost factor of a cell inside the inflated footprint
}  // namespace

void NavigationFunction::build(double gx, double gy, const LocalObstacles& obstacles,
                               const PeopleFreeGrid* people_free) {
  // The grid shares the anchor of the distance grid, so that the navigation function stays consistent
  // while the robot descends it (a grid moving with the robot makes the path flip between alternatives).
  const uint64_t people_key = people_free ? people_free->version() : ~0ull;
  if (builds_ == obstacles.gridBuilds() && people_version_ == people_key && std::hypot(gx - gx_, gy - gy_) <= 0.5 * res_)
    return;
  builds_ = obstacles.gridBuilds();
  people_version_ = people_key;
  gx_ = gx;
  gy_ = gy;
  n_ = std::max(4, static_cast<int>(std::ceil(2.0 * p_.nav_extent / res_)));
  ox_ = obstacles.anchorX() - 0.5 * n_ * res_;
  oy_ = obstacles.anchorY() - 0.5 * n_ * res_;
  fillCosts(obstacles.grid(), people_free ? &people_free->grid() : nullptr);
  propagate(seeds(gx, gy, &snapped_));
}

void NavigationFunction::fillCosts(const DistanceGrid& grid, const DistanceGrid* people_free) {
  // the distance grid under-estimates by up to 2*sqrt(2)*res; compensate a part (guidance only)
  const double comp = p_.grid_resolution;
  const size_t cells = static_cast<size_t>(n_) * n_;
  h_.assign(cells, kInf);
  blocked_.assign(cells, 0);
  const double R = p_.inflatedRadius();
  const double R_hard = p_.footprint_radius + p_.marginAt(0.0);
  cost_.assign(cells, 1.0f);
  for (int iy = 0; iy < n_; ++iy)
    for (int ix = 0; ix < n_; ++ix) {
      const size_t i = static_cast<size_t>(iy) * n_ + ix;
      const double x = ox_ + (ix + 0.5) * res_, y = oy_ + (iy + 0.5) * res_;
      const double d = grid.distance(x, y) + comp;
      // without people the static distance is the full one; with them, cells that only people block
      // stay passable at nav_people_cost (they step aside) instead of the obstacle penalty
      const double ds = people_free ? people_free->distance(x, y) + comp : d;
      blocked_[i] = ds < R;
      // blocked cells are traversable only at a high penalty; cells near obstacles cost more so the
      // path keeps a buffer beyond the margin where there is room. With a speed-scaled margin the
      // penalty starts at the smallest margin (R_hard): between it and R (a narrow door the robot passes
      // slowly) the cost rises linearly from the margin's to the penalty, so the path runs through the
      // gap's middle and a detour through a wide gap beats a squeeze through a narrow one.
      double near = 1.0 + p_.nav_near_cost * std::max(0.0, 1.0 - (ds - R) / p_.nav_buffer);
      if (ds < R && R > R_hard)  // a gap the robot passes only slowly: toward the obstacle penalty
        near = 1.0 + p_.nav_near_cost + (kBlockedCost - 1.0 - p_.nav_near_cost) * (R - ds) / (R - R_hard);
      if (ds < R_hard)
        cost_[i] = kBlockedCost;
      else if (d < R)
        cost_[i] = static_cast<float>(std::max(near, p_.nav_people_cost));
      else
        cost_[i] = static_cast<float>(near);
    }
}

double NavigationFunction::centreDistance(double gx, double gy, int ix, int iy) const {
  return std::hypot(gx - (ox_ + (ix + 0.5) * res_), gy - (oy_ + (iy + 0.5) * res_));
}

std::vector<std::pair<int, double>> NavigationFunction::seeds(double gx, double gy, bool* snapped) const {
  // The goal cell, or the border cells when the goal is outside (free ones preferred).
  std::vector<std::pair<int, double>> seeds;
  *snapped = false;
  const int n = n_;
  const int gix = static_cast<int>(std::floor((gx - ox_) / res_));
  const int giy = static_cast<int>(std::floor((gy - oy_) / res_));
  if (gix >= 0 && giy >= 0 && gix < n && giy < n) {
    // A goal inside the inflated footprint (the target stands behind a desk or next to a wall): seed the
    // free cells near it instead, so the path ends where the robot fits rather than at the least bad
    // way through the penalty zone (which flips between alternatives as the scan changes).
    if (blocked_[giy * n + gix] && p_.goal_snap_radius > 0) {
      const int r = static_cast<int>(std::ceil(p_.goal_snap_radius / res_));
      for (int iy = std::max(0, giy - r); iy <= std::min(n - 1, giy + r); ++iy)
        for (int ix = std::max(0, gix - r); ix <= std::min(n - 1, gix + r); ++ix) {
          const double dc = centreDistance(gx, gy, ix, iy);
          if (dc <= p_.goal_snap_radius && !blocked_[iy * n + ix]) seeds.push_back({iy * n + ix, dc});
        }
    }
    *snapped = !seeds.empty();
    if (seeds.empty()) seeds.push_back({giy * n + gix, centreDistance(gx, gy, gix, giy)});
    return seeds;
  }
  for (int pass = 0; pass < 2 && seeds.empty(); ++pass)
    for (int i = 0; i < n; ++i)
      for (int side = 0; side < 4; ++side) {
        const int ix = side == 0 ? 0 : side == 1 ? n - 1 : i;
        const int iy = side == 2 ? 0 : side == 3 ? n - 1 : i;
        if (pass == 0 && blocked_[iy * n + ix]) continue;
        seeds.push_back({iy * n + ix, centreDistance(gx, gy, ix, iy)});
      }
  return seeds;
}

void NavigationFunction::propagate(const std::vector<std::pair<int, double>>& seeds) {
  offset_ = kInf;
  for (const auto& sd : seeds) offset_ = std::min(offset_, sd.second);
  // Dial's bucket queue (label-correcting: an improved cell is pushed again), costs relative to
  // the nearest seed.
  const double w = 0.02;
  double spread = 0;
  for (const auto& sd : seeds) spread = std::max(spread, sd.second - offset_);
  const double max_edge = kDiagonal * res_ * std::max({static_cast<double>(kBlockedCost), 1.0 + p_.nav_near_cost, p_.nav_people_cost});
  const size_t nb = static_cast<size_t>(std::ceil((spread + max_edge) / w)) + 4;
  if (buckets_.size() < nb) buckets_.resize(nb);
  for (auto& bk : buckets_) bk.clear();
  size_t count = 0;
  auto push = [&](int idx, double c) {
    buckets_[static_cast<size_t>(c / w) % nb].push_back({idx, c});
    ++count;
  };
  for (const auto& sd : seeds) {
    const double c = sd.second - offset_;
    if (c < h_[sd.first]) {
      h_[sd.first] = c;
      push(sd.first, c);
    }
  }
  const int dx[8] = {1, -1, 0, 0, 1, 1, -1, -1}, dy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  const double step[8] = {1, 1, 1, 1, kDiagonal, kDiagonal, kDiagonal, kDiagonal};
  size_t cur = 0;
  while (count > 0) {
    auto& bk = buckets_[cur % nb];
    if (bk.empty()) {
      ++cur;
      continue;
    }
    const auto top = bk.back();
    bk.pop_back();
    --count;
    if (top.second > h_[top.first]) continue;  // stale
    const int ix = top.first % n_, iy = top.first / n_;
    for (int k = 0; k < 8; ++k) {
      const int jx = ix + dx[k], jy = iy + dy[k];
      if (jx < 0 || jy < 0 || jx >= n_ || jy >= n_) continue;
      const int j = jy * n_ + jx;
      const double c = top.second + step[k] * res_ * cost_[j];
      if (c < h_[j]) {
        h_[j] = c;
        push(j, c);
      }
    }
  }
}

Point2 NavigationFunction::carrot(double x, double y, double lookahead) const {
  int ix = std::min(std::max(static_cast<int>((x - ox_) / res_), 0), n_ - 1);
  int iy = std::min(std::max(static_cast<int>((y - oy_) / res_), 0), n_ - 1);
  const int steps = static_cast<int>(std::ceil(lookahead / res_));
  double travelled = 0;
  for (int s = 0; s < steps && travelled < lookahead; ++s) {
    double best = h_[static_cast<size_t>(iy) * n_ + ix];
    int bx = ix, by = iy;
    for (int ddy = -1; ddy <= 1; ++ddy)
      for (int ddx = -1; ddx <= 1; ++ddx) {
        const int jx = ix + ddx, jy = iy + ddy;
        if (jx < 0 || jy < 0 || jx >= n_ || jy >= n_) continue;
        const double hj = h_[static_cast<size_t>(jy) * n_ + jx];
        if (hj < best) {
          best = hj;
          bx = jx;
          by = jy;
        }
      }
    if (bx == ix && by == iy) break;
    travelled += res_ * ((bx != ix && by != iy) ? kDiagonal : 1.0);
    ix = bx;
    iy = by;
  }
  return {ox_ + (ix + 0.5) * res_, oy_ + (iy + 0.5) * res_};
}

}  // namespace hf_local_planner
