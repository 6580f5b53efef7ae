// SAFER-style dynamic-window local planner with braking-feasibility constraints and an independent
// emergency stop (ROS-free; used by local_planner_node and by the Python module planner_core).
//
// A composition, as dwa_local_planner composes its critics:
//   LocalObstacles     the obstacle points and their distance grid (anchored in odom)
//   PeopleTracker      detected people, associated and their velocities fitted
//   WalkingPeople      walking people as moving discs in the rollouts
//   PeopleFreeGrid     the obstacles away from people (the navigation function lets its path through them)
//   NavigationFunction the path cost to the goal (Dijkstra over the local grid)
//   NominalController  the command without obstacles (request or goal controller)
//   TrajectoryGenerator the dynamic window, the sampled commands and their rollouts
//   CollisionChecker   a rollout against the obstacles and walking people
//   PeopleMargin       detected people's points (own grid) keep the full margin (speed-scaled margin)
//   critics            braking feasibility, command tracking, clearance, centring, progress, recovery
//   EmergencyStop      the independent corridor check on the final command
#pragma once

#include <string>
#include <vector>

#include "hf_local_planner/collision_checker.h"
#include "hf_local_planner/critics/braking_feasibility_critic.h"
#include "hf_local_planner/critics/centring_critic.h"
#include "hf_local_planner/critics/clearance_critic.h"
#include "hf_local_planner/critics/command_tracking_critic.h"
#include "hf_local_planner/critics/progress_critic.h"
#include "hf_local_planner/critics/recovery_critic.h"
#include "hf_local_planner/distance_grid.h"
#include "hf_local_planner/emergency_stop.h"
#include "hf_local_planner/local_obstacles.h"
#include "hf_local_planner/navigation_function.h"
#include "hf_local_planner/nominal_controller.h"
#include "hf_local_planner/params.h"
#include "hf_local_planner/people_free_grid.h"
#include "hf_local_planner/people_margin.h"
#include "hf_local_planner/people_tracker.h"
#include "hf_local_planner/trajectory_generator.h"
#include "hf_local_planner/types.h"
#include "hf_local_planner/walking_people.h"

namespace hf_local_planner {

class Planner {
 public:
  explicit Planner(const PlannerParams& params = PlannerParams());
  Planner(const Planner&) = delete;  // the parts refer to params_
  Planner& operator=(const Planner&) = delete;

  // Obstacle points in odom (z ignored). Non-finite points are dropped (counted). An empty set is
  // valid (free space). `stamp` is the time of the data.
  void setObstacles(const std::vector<Point2>& pts, double stamp) { obstacles_.set(pts, stamp); }
  void setObstacles(const double* xy, size_t n, size_t stride, double stamp) { obstacles_.set(xy, n, stride, stamp); }
  void clearObstacles() { obstacles_.clear(); }  // back to "no data" (stale)

  // Detected people (centres in odom, `stamp` = time of the detections). With nav_people_radius > 0
  // the obstacle points within that radius of a person do not block the navigation function
  // (PeopleFreeGrid); with people_predict_decel > 0 they walk in the rollouts (WalkingPeople). People
  // older than obstacle_timeout are ignored. Non-finite centres are dropped.
  void setPeople(const std::vector<Point2>& centres, double stamp) { people_.set(centres, stamp); }
  void clearPeople() { people_.clear(); }
  size_t peopleCount() const { return people_.centres().size(); }
  const std::vector<PersonTrack>& peopleTracks() const { return people_.tracks(); }
  const std::vector<MovingPerson>& movingPeople() const { return walking_.discs(); }

  // One control cycle at time `now`.
  PlanOutput plan(const RobotState& state, const Request& request, double now);

  const PlannerParams& params() const { return params_; }
  // Between cycles (dynamic_reconfigure): new weights and gains, lower limits. The grids keep the size the
  // start-up limits need, so a limit must never rise above its start-up value (the node ensures it).
  void setParams(const PlannerParams& params) { params_ = params; }
  uint32_t interventions() const { return interventions_; }
  size_t droppedPoints() const { return obstacles_.dropped(); }
  size_t obstacleCount() const { return obstacles_.size(); }
  void resetInterventions() { interventions_ = 0; }

  // Keep the rollouts of the last cycle (for rviz); off by default (costs time).
  void setRecordRollouts(bool on) { record_ = on; }
  const std::vector<Rollout>& rollouts() const { return rollouts_; }
  int chosenRollout() const { return chosen_; }
  // Benchmarks: always search the full window as well.
  void setForceFullWindow(bool on) { force_full_ = on; }

  // --- building blocks, public for tests and the Python module's debugging aid ---
  Window dynamicWindow(double v, double omega) const { return generator_.dynamicWindow(v, omega); }
  double brakingArc(double v, double omega) const { return generator_.brakingArc(v, omega); }
  void prepareGrid(double cx, double cy) { obstacles_.prepareGrid(cx, cy); }
  const DistanceGrid& grid() const { return obstacles_.grid(); }
  // A rollout as the critics see it (Trajectory: contact_arc, stop_arc, min_clearance, time_to_contact, end
  // and horizon poses, recovery gains), its admissibility and its smallest distance to the goal.
  struct Evaluation : Trajectory {
    bool admissible = false;
    double min_goal_dist = 0;
  };
  // Evaluate command (v, omega) from s against the current grid (prepareGrid first) and the last cycle's
  // navigation function and walking people.
  Evaluation evaluate(const RobotState& s, double v, double omega, const Request* goal,
                      std::vector<Point2>* points = nullptr) const;

 private:
  struct Search;
  // The cycle's stages; each returns true when it decided the output.
  bool rejectStaleInputs(const RobotState& s, double now, PlanOutput* out) const;
  bool brakeWithoutRequest(const RobotState& s, const Request& r, double now, Command* desired, PlanOutput* out);
  void prepareWorld(const RobotState& s, const Request& r, double now, Command* desired, PlanStatus* st);
  void search(const RobotState& s, const Request& r, const Command& desired, const Window& W, PlanOutput* out);
  void consider(const RobotState& s, const Command& c, bool is_nominal, Search* search);
  void choose(const RobotState& s, const Request& r, const Command& desired, const Search& search, PlanOutput* out) const;
  void applyEmergencyStop(const RobotState& s, PlanOutput* out) const;
  PlanOutput finish(PlanOutput out, double t0_ms);
  ClearanceField clearanceField() const;

  PlannerParams params_;
  TrajectoryGenerator generator_;
  LocalObstacles obstacles_;
  PeopleTracker people_;
  WalkingPeople walking_;
  PeopleMargin people_margin_;
  PeopleFreeGrid people_free_;
  NavigationFunction navigation_;
  NominalController nominal_;
  CollisionChecker checker_;
  EmergencyStop estop_;
  BrakingFeasibilityCritic braking_critic_;
  CommandTrackingCritic tracking_critic_;
  ClearanceCritic clearance_critic_;
  CentringCritic centring_critic_;
  ProgressCritic progress_critic_;
  RecoveryCritic recovery_critic_;
  std::vector<const TrajectoryCritic*> critics_;  // in scoring order
  bool nav_active_ = false;   // this cycle's goal is steered along navigation_
  bool nav_people_ = false;   // this cycle's navigation_ lets its path through people
  uint32_t interventions_ = 0;
  bool record_ = false;
  std::vector<Rollout> rollouts_;
  int chosen_ = -1;
  bool force_full_ = false;
  bool keep_samples_ = false;     // this cycle's rollouts keep their samples (goal or recording)
  Trajectory traj_;               // scratch of consider()
  std::vector<Command> samples_;  // scratch of search()
};

}  // namespace hf_local_planner
