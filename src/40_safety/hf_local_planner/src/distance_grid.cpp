#include "hf_local_planner/distance_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hf_local_planner {
namespace {
constexpr float kInf = 1e20f;

// 1D squared-distance transform of f (length n) into d (Felzenszwalb & Huttenlocher 2012).
void dt1d(const float* f, float* d, int n, int* v, float* z) {
  int k = 0;
  v[0] = 0;
  z[0] = -kInf;
  z[1] = kInf;
  for (int q = 1; q < n; ++q) {
    if (f[q] >= kInf) continue;  // empty cells never become a parabola vertex
    if (f[v[k]] >= kInf) {       // first finite vertex replaces the (infinite) placeholder
      v[0] = q;
      k = 0;
      z[0] = -kInf;
      z[1] = kInf;
      continue;
    }
    float s;
    while (true) {
      const int p = v[k];
      s = ((f[q] + float(q) * q) - (f[p] + float(p) * p)) / (2.0f * (q - p));
      if (s <= z[k] && k > 0) {
        --k;
        continue;
      }
      break;
    }
    if (s <= z[k]) {  // k == 0 and dominated: replace
      v[0] = q;
      z[0] = -kInf;
      z[1] = kInf;
      continue;
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = kInf;
  }
  if (f[v[0]] >= kInf) {
    for (int q = 0; q < n; ++q) d[q] = kInf;
    return;
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    const float dq = float(q - v[k]);
    d[q] = dq * dq + f[v[k]];
  }
}
}  // namespace

void DistanceGrid::build(double cx, double cy, double half_size, double res, const std::vector<Point2>& pts,
                         bool with_buckets) {
  res_ = res;
  n_ = std::max(2, static_cast<int>(std::ceil(2.0 * half_size / res)));
  const double side = n_ * res;
  ox_ = cx - 0.5 * side;
  oy_ = cy - 0.5 * side;
  half_diag_ = res * std::sqrt(0.5);
  const size_t cells = static_cast<size_t>(n_) * n_;
  sq_.assign(cells, kInf);
  occupied_ = 0;
  for (const auto& p : pts) {
    const double fx = (p.x - ox_) / res, fy = (p.y - oy_) / res;
    if (!(fx >= 0 && fy >= 0 && fx < n_ && fy < n_)) continue;  // also rejects NaN
    const size_t idx = static_cast<size_t>(fy) * n_ + static_cast<size_t>(fx);
    if (sq_[idx] != 0.0f) {
      sq_[idx] = 0.0f;
      ++occupied_;
    }
  }
  // coarse buckets (counting sort)
  nb_ = with_buckets ? std::max(1, static_cast<int>(std::ceil(side / bres_))) : 0;
  const size_t bcells = static_cast<size_t>(nb_) * nb_;
  bstart_.assign(bcells + 1, 0);
  auto bucket = [&](const Point2& p) -> long {
    const double fx = (p.x - ox_) / bres_, fy = (p.y - oy_) / bres_;
    if (!(fx >= 0 && fy >= 0 && fx < nb_ && fy < nb_)) return -1;
    return static_cast<long>(fy) * nb_ + static_cast<long>(fx);
  };
  for (const auto& p : pts) {
    const long b = bucket(p);
    if (b >= 0) ++bstart_[b + 1];
  }
  for (size_t i = 0; i < bcells; ++i) bstart_[i + 1] += bstart_[i];
  bpts_.resize(bstart_[bcells]);
  {
    std::vector<int> fill(bstart_.begin(), bstart_.end() - 1);
    for (const auto& p : pts) {
      const long b = bucket(p);
      if (b >= 0) bpts_[fill[b]++] = p;
    }
  }
  dist_.assign(cells, kInf);
  if (occupied_ == 0) return;
  f_.resize(n_);
  d_.resize(n_);
  v_.resize(n_);
  z_.resize(n_ + 1);
  // columns (along y) then rows (along x)
  for (int ix = 0; ix < n_; ++ix) {
    for (int iy = 0; iy < n_; ++iy) f_[iy] = sq_[static_cast<size_t>(iy) * n_ + ix];
    dt1d(f_.data(), d_.data(), n_, v_.data(), z_.data());
    for (int iy = 0; iy < n_; ++iy) sq_[static_cast<size_t>(iy) * n_ + ix] = d_[iy];
  }
  const float r = static_cast<float>(res);
  for (int iy = 0; iy < n_; ++iy) {
    float* row = &sq_[static_cast<size_t>(iy) * n_];
    dt1d(row, d_.data(), n_, v_.data(), z_.data());
    float* out = &dist_[static_cast<size_t>(iy) * n_];
    for (int ix = 0; ix < n_; ++ix) out[ix] = d_[ix] >= kInf ? kInf : std::sqrt(d_[ix]) * r;
  }
}

double DistanceGrid::distance(double x, double y) const {
  if (!std::isfinite(x) || !std::isfinite(y) || n_ == 0) return -std::numeric_limits<double>::infinity();
  const double side = n_ * res_;
  // obstacles outside the grid are at least this far
  const double border = std::min(std::min(x - ox_, ox_ + side - x), std::min(y - oy_, oy_ + side - y));
  if (border <= 0) return 0.0;
  int ix = static_cast<int>((x - ox_) / res_), iy = static_cast<int>((y - oy_) / res_);
  ix = std::min(std::max(ix, 0), n_ - 1);
  iy = std::min(std::max(iy, 0), n_ - 1);
  const double ccx = ox_ + (ix + 0.5) * res_, ccy = oy_ + (iy + 0.5) * res_;
  const double off = std::sqrt((x - ccx) * (x - ccx) + (y - ccy) * (y - ccy));
  const float f = dist_[static_cast<size_t>(iy) * n_ + ix];
  const double inner = f >= kInf ? std::numeric_limits<double>::infinity() : double(f) - off - half_diag_;
  return std::min(inner, border);
}

double DistanceGrid::segmentDistance(double ax, double ay, double bx, double by, double limit) const {
  if (n_ == 0 || !std::isfinite(ax + ay + bx + by)) return -std::numeric_limits<double>::infinity();
  const double side = n_ * res_;
  auto border = [&](double x, double y) {
    return std::min(std::min(x - ox_, ox_ + side - x), std::min(y - oy_, oy_ + side - y));
  };
  double best = std::min(limit, std::max(0.0, std::min(border(ax, ay), border(bx, by))));
  const double dx = bx - ax, dy = by - ay, l2 = dx * dx + dy * dy;
  const int x0 = std::max(0, static_cast<int>(std::floor((std::min(ax, bx) - best - ox_) / bres_)));
  const int x1 = std::min(nb_ - 1, static_cast<int>(std::floor((std::max(ax, bx) + best - ox_) / bres_)));
  const int y0 = std::max(0, static_cast<int>(std::floor((std::min(ay, by) - best - oy_) / bres_)));
  const int y1 = std::min(nb_ - 1, static_cast<int>(std::floor((std::max(ay, by) + best - oy_) / bres_)));
  double best2 = best * best;
  if (nb_ == 0) return std::min(best, std::max(0.0, distance(0.5 * (ax + bx), 0.5 * (ay + by)) - 0.5 * std::sqrt(l2)));
  for (int iy = y0; iy <= y1; ++iy)
    for (int ix = x0; ix <= x1; ++ix) {
      const size_t b = static_cast<size_t>(iy) * nb_ + ix;
      for (int k = bstart_[b]; k < bstart_[b + 1]; ++k) {
        const Point2& p = bpts_[k];
        double u = l2 > 0 ? ((p.x - ax) * dx + (p.y - ay) * dy) / l2 : 0.0;
        u = u < 0 ? 0 : (u > 1 ? 1 : u);
        const double ex = p.x - (ax + u * dx), ey = p.y - (ay + u * dy);
        const double d2 = ex * ex + ey * ey;
        if (d2 < best2) best2 = d2;
      }
    }
  return std::sqrt(best2);
}

double DistanceGrid::exactDistance(double x, double y, const std::vector<Point2>& pts) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& p : pts) best = std::min(best, (p.x - x) * (p.x - x) + (p.y - y) * (p.y - y));
  return std::sqrt(best);
}

}  // namespace hf_local_planner
