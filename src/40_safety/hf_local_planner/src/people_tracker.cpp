#include "hf_local_planner/people_tracker.h"

#include <algorithm>
#include <cmath>

namespace hf_local_planner {
namespace {
constexpr double kCoast = 0.3;  // s a person the detector missed keeps their track (and their motion)
constexpr double kMerge = 0.4;  // m, one person seen by two cameras (or twice by one) is one detection
}  // namespace

void PeopleTracker::set(const std::vector<Point2>& centres, double stamp) {
  centres_.clear();
  for (const auto& c : centres)
    if (std::isfinite(c.x) && std::isfinite(c.y)) centres_.push_back(c);
  stamp_ = std::isfinite(stamp) ? stamp : kNever;
  update(stamp_);
}

void PeopleTracker::clear() {
  centres_.clear();
  stamp_ = kNever;
  tracks_.clear();
  tracks_stamp_ = kNever;
  ++version_;
}

bool PeopleTracker::fresh(double now) const {
  return std::isfinite(now) && std::fabs(now - stamp_) <= p_.obstacle_timeout;
}

std::vector<Point2> PeopleTracker::mergedDetections() const {
  std::vector<Point2> det;
  std::vector<int> count;
  for (const auto& c : centres_) {
    size_t j = 0;
    while (j < det.size() && std::hypot(c.x - det[j].x, c.y - det[j].y) > kMerge) ++j;
    if (j == det.size()) {
      det.push_back(c);
      count.push_back(1);
    } else {
      const int n = ++count[j];
      det[j].x += (c.x - det[j].x) / n;
      det[j].y += (c.y - det[j].y) / n;
    }
  }
  return det;
}

std::vector<int> PeopleTracker::associate(const std::vector<Point2>& det, double dt,
                                          std::vector<unsigned char>* used) const {
  // greedy nearest-neighbour association within what a person can walk since the last stamp
  const double gate = 0.3 + p_.people_max_speed * (std::isfinite(dt) ? dt : 0.0);
  std::vector<std::array<double, 3>> pairs;  // (distance, detection, track)
  for (size_t i = 0; i < det.size(); ++i)
    for (size_t k = 0; k < tracks_.size(); ++k) {
      const double d = std::hypot(det[i].x - tracks_[k].x, det[i].y - tracks_[k].y);
      if (d <= gate) pairs.push_back({d, static_cast<double>(i), static_cast<double>(k)});
    }
  std::sort(pairs.begin(), pairs.end());
  std::vector<int> track_of(det.size(), -1);
  used->assign(tracks_.size(), 0);
  for (const auto& pr : pairs) {
    const int i = static_cast<int>(pr[1]), k = static_cast<int>(pr[2]);
    if (track_of[i] >= 0 || (*used)[k]) continue;
    track_of[i] = k;
    (*used)[k] = 1;
  }
  return track_of;
}

void PeopleTracker::fitVelocity(PersonTrack* t) const {
  // least-squares line through the window (a detection's noise over one frame would be m/s)
  const double window = p_.people_velocity_window;
  const size_t n = t->history.size();
  if (!(n >= 3 && t->history.back()[0] - t->history.front()[0] >= 0.4 * window)) return;
  double mt = 0, mx = 0, my = 0;
  for (const auto& h : t->history) {
    mt += h[0];
    mx += h[1];
    my += h[2];
  }
  mt /= n;
  mx /= n;
  my /= n;
  double stt = 0, stx = 0, sty = 0;
  for (const auto& h : t->history) {
    stt += (h[0] - mt) * (h[0] - mt);
    stx += (h[0] - mt) * (h[1] - mx);
    sty += (h[0] - mt) * (h[2] - my);
  }
  if (stt > 0) {
    t->vx = stx / stt;
    t->vy = sty / stt;
    if (!(std::hypot(t->vx, t->vy) <= p_.people_max_speed)) t->vx = t->vy = 0;
  }
  creditOnlyConfirmedSpeed(t);
}

void PeopleTracker::creditOnlyConfirmedSpeed(PersonTrack* t) const {
  const double speed = std::hypot(t->vx, t->vy);
  if (!(p_.people_stop_window > 0 && speed > 0)) return;
  // The line over the window still says "walking" for half a window after a person stopped dead: credit
  // at most the speed along the fitted direction that the detections of the last people_stop_window
  // confirm (the newest against the oldest within it; none if they are not apart in time).
  const auto& newest = t->history.back();
  size_t k = t->history.size() - 1;
  while (k > 0 && t->history[k - 1][0] >= newest[0] - p_.people_stop_window - 1e-9) --k;
  const auto& oldest = t->history[k];
  const double span = newest[0] - oldest[0];
  double confirmed = 0.0;
  if (span >= 0.5 * p_.people_stop_window)
    confirmed = ((newest[1] - oldest[1]) * t->vx + (newest[2] - oldest[2]) * t->vy) / (speed * span);
  const double f = std::max(0.0, std::min(speed, confirmed)) / speed;
  t->vx *= f;
  t->vy *= f;
}

void PeopleTracker::update(double stamp) {
  if (!(p_.people_predict_decel > 0) || !std::isfinite(stamp)) {
    if (!tracks_.empty()) ++version_;
    tracks_.clear();
    tracks_stamp_ = kNever;
    return;
  }
  if (std::isfinite(tracks_stamp_) && stamp <= tracks_stamp_ + 1e-6) return;  // the same frame again
  const double window = p_.people_velocity_window;
  const double dt = std::isfinite(tracks_stamp_) ? stamp - tracks_stamp_ : kInf;
  if (!(dt <= window)) tracks_.clear();  // a gap: the old tracks say nothing about now
  const std::vector<Point2> det = mergedDetections();
  std::vector<unsigned char> used;
  const std::vector<int> track_of = associate(det, dt, &used);
  std::vector<PersonTrack> next(det.size());
  for (size_t i = 0; i < det.size(); ++i) {
    PersonTrack& t = next[i];
    if (track_of[i] >= 0) t.history.swap(tracks_[track_of[i]].history);
    t.history.push_back({stamp, det[i].x, det[i].y});
    while (!t.history.empty() && t.history.front()[0] < stamp - window - 1e-9) t.history.pop_front();
    t.x = det[i].x;
    t.y = det[i].y;
    fitVelocity(&t);
  }
  // a person the detector missed in this frame keeps their history for a moment (not predicted meanwhile)
  for (size_t k = 0; k < tracks_.size(); ++k)
    if (!used[k] && !tracks_[k].history.empty() && tracks_[k].history.back()[0] >= stamp - kCoast)
      next.push_back(std::move(tracks_[k]));
  tracks_.swap(next);
  tracks_stamp_ = stamp;
  ++version_;
}

}  // namespace hf_local_planner
