// The arrival rate of one input against the rate it should come at (ROS-free): a lidar at half rate or a
// starved odometry driver still delivers fresh data, so no staleness timeout fires, yet the consumer works on
// half the information. obstacle_map_node and hf_local_planner's node report the drop in their diagnostics
// with the topic and both rates. Times are the caller's clock (ROS time, so the simulator's clock in
// simulation); a jump back of the clock (a looping bag) starts the observation again.
// Not diagnostic_updater::FrequencyStatus: its window is counted in diagnostics runs on ros::Time::now() and
// it gives the measured rate only as a formatted value, where the reason needs the number.
#pragma once

#include <deque>
#include <string>

namespace hf_obstacle_map {

class RateMonitor {
 public:
  // expected_hz <= 0: the rate is not checked (problem() is always ""). A rate below
  // min_fraction * expected_hz over the last window_s is a problem.
  explicit RateMonitor(double expected_hz = 0.0, double window_s = 2.0, double min_fraction = 0.75);

  void tick(double now);  // a message arrived
  // Messages per second over the last window_s; NaN until window_s have passed since the first message (or
  // since the clock jumped back). A silent input reads 0 (its staleness is reported by the node anyway).
  double rate(double now);
  // "" or why the rate is too low, e.g. "lidar/points at 5.0 Hz, expected 10.0 Hz (< 7.5 Hz over 2.0 s)".
  std::string problem(const std::string& topic, double now);

  double expected() const { return expected_; }

 private:
  void restartIfClockJumped(double now);

  double expected_, window_, min_fraction_;
  std::deque<double> arrivals_;  // within the last window_
  double since_;                 // first message of the observation (NaN: none yet)
};

}  // namespace hf_obstacle_map
