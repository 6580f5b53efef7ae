#include "hf_obstacle_map/rate_monitor.h"

#include <cmath>
#include <cstdio>
#include <limits>

namespace hf_obstacle_map {

RateMonitor::RateMonitor(double expected_hz, double window_s, double min_fraction)
    : expected_(expected_hz), window_(window_s), min_fraction_(min_fraction),
      since_(std::numeric_limits<double>::quiet_NaN()) {}

void RateMonitor::restartIfClockJumped(double now) {
  if (!arrivals_.empty() && now < arrivals_.back()) arrivals_.clear();
  if (std::isfinite(since_) && now < since_) since_ = std::numeric_limits<double>::quiet_NaN();
}

void RateMonitor::tick(double now) {
  if (!std::isfinite(now)) return;
  restartIfClockJumped(now);
  if (!std::isfinite(since_)) since_ = now;
  arrivals_.push_back(now);
  while (!arrivals_.empty() && arrivals_.front() <= now - window_) arrivals_.pop_front();
}

double RateMonitor::rate(double now) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (!std::isfinite(now)) return nan;
  restartIfClockJumped(now);
  if (!std::isfinite(since_) || now - since_ < window_) return nan;
  while (!arrivals_.empty() && arrivals_.front() <= now - window_) arrivals_.pop_front();
  return arrivals_.size() / window_;
}

std::string RateMonitor::problem(const std::string& topic, double now) {
  if (!(expected_ > 0)) return "";
  const double r = rate(now);
  if (!(r < min_fraction_ * expected_)) return "";  // NaN (not judged yet) or fast enough
  char buf[160];
  std::snprintf(buf, sizeof buf, " at %.1f Hz, expected %.1f Hz (< %.1f Hz over %.1f s)", r, expected_,
                min_fraction_ * expected_, window_);
  return topic + buf;
}

}  // namespace hf_obstacle_map
