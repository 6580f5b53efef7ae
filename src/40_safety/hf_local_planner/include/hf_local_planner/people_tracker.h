// People tracks for the rollouts: detections (odom centres) associated frame to frame and their velocity
// fitted over people_velocity_window (only with people_predict_decel > 0).
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <vector>

#include "hf_local_planner/params.h"
#include "hf_local_planner/types.h"

namespace hf_local_planner {

// A tracked person (odom, at the stamp of their last detection).
struct PersonTrack {
  double x = 0, y = 0, vx = 0, vy = 0;
  std::deque<std::array<double, 3>> history;  // (stamp, x, y)
};

class PeopleTracker {
 public:
  explicit PeopleTracker(const PlannerParams& params) : p_(params) {}

  // The detected people (centres in odom) at `stamp`; non-finite centres are dropped. Detections closer
  // than 0.4 m are merged (one person seen by two cameras) and associated with the tracks by nearest
  // neighbour within what a person walks since the last stamp.
  void set(const std::vector<Point2>& centres, double stamp);
  void clear();

  const std::vector<Point2>& centres() const { return centres_; }  // as detected (finite ones)
  double stamp() const { return stamp_; }
  // The detections are within obstacle_timeout of now.
  bool fresh(double now) const;
  const std::vector<PersonTrack>& tracks() const { return tracks_; }
  uint64_t version() const { return version_; }  // changes whenever the tracks do

 private:
  void update(double stamp);
  std::vector<Point2> mergedDetections() const;
  // Index of the track of each detection (-1: new); used[k] for the tracks taken.
  std::vector<int> associate(const std::vector<Point2>& det, double dt, std::vector<unsigned char>* used) const;
  void fitVelocity(PersonTrack* t) const;
  void creditOnlyConfirmedSpeed(PersonTrack* t) const;

  const PlannerParams& p_;
  std::vector<Point2> centres_;
  double stamp_ = kNever;
  std::vector<PersonTrack> tracks_;
  double tracks_stamp_ = kNever;
  uint64_t version_ = 0;
};

}  // namespace hf_local_planner
