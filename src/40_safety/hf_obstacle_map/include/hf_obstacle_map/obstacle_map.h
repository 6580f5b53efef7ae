// ROS-free rolling OctoMap around the robot: ray-cast insertion (free space along every ray, so moving people
// clear), pruning of voxels beyond a radius from the robot and a 2D projection of the occupied voxels.
// Voxels hit near a detected person decay once they are no longer hit: the rays that would clear them often
// never come, because the spot a person left falls into the lidar's blind zone as the robot follows (a
// Mid-360 0.55 m up sees nothing below 0.48 m within 0.56 m), and ghost legs stop the robot.
#pragma once

#include <cstddef>
#include <limits>
#include <unordered_map>
#include <memory>
#include <vector>

#include <Eigen/Core>
#include <octomap/OcTree.h>

#include "hf_obstacle_map/cloud_filter.h"

namespace hf_obstacle_map {

struct MapParams {
  double resolution = 0.10;           // m, OcTree leaf size
  double max_ray_range = 8.0;         // m, rays are truncated here (free space only beyond)
  double map_radius = 8.0;            // m, voxels farther (in xy) from the robot are deleted
  double prob_hit = 0.70;             // OctoMap sensor model
  double prob_miss = 0.35;
  double clamp_min = 0.12;
  double clamp_max = 0.90;            // low max clamp so that a voxel a person left clears within a few scans
  double occupancy_threshold = 0.50;
  double min_obstacle_z = 0.0;        // m in the map frame: occupied voxels outside [min, max] are not published
  double max_obstacle_z = 2.0;
  int prune_every = 50;               // rebuild the rolling window every N updates (5 s at 10 Hz)
  double people_radius = 0.0;         // m (xy): hits this close to a detected person are dynamic (0 = off)
  double dynamic_decay_time = 1.0;    // s: a dynamic voxel not hit for this long is set free
  bool publish_dynamic = true;        // false: obstacles2d() leaves the dynamic voxels (people) out, for a
                                      // consumer that takes people from the live scan (the planner)
  void validate() const;              // throws std::invalid_argument
};

struct UpdateStats {
  std::size_t obstacle_points = 0;  // endpoints marked occupied
  std::size_t clearing_points = 0;  // free-only rays
  std::size_t free_cells = 0;       // cells updated as free
  std::size_t free_cells_cached = 0;  // free cells skipped: already clamped free (no change possible)
  std::size_t occupied_cells = 0;   // cells updated as occupied
  std::size_t pruned = 0;           // leaves deleted by the rolling window
  std::size_t dynamic_voxels = 0;   // occupied voxels last hit near a person (after this update)
  std::size_t decayed = 0;          // dynamic voxels set free by this update
  double insert_ms = 0.0;           // ray casting + tree update
  double prune_ms = 0.0;
};

class ObstacleMap {
 public:
  explicit ObstacleMap(const MapParams& params);
  const MapParams& params() const { return params_; }

  // All clouds and points in the map (odom) frame. `clearing` points only free the cells along their ray
  // (their endpoint is not marked). Then deletes the leaves outside map_radius around robot_xy.
  // `stamp` (s, the cloud's) and `people` (detected person centres, odom xy, fresh at `stamp`) drive the decay
  // of dynamic voxels when people_radius > 0: a hit within people_radius of a person marks its voxel dynamic,
  // a hit elsewhere makes it static again (never decays), and dynamic voxels not hit for dynamic_decay_time
  // are set free. Without a finite stamp nothing decays.
  UpdateStats update(const Cloud& obstacles, const Cloud* clearing, const Eigen::Vector3f& sensor_origin,
                     const Eigen::Vector2f& robot_xy, double stamp = std::numeric_limits<double>::quiet_NaN(),
                     const std::vector<Eigen::Vector2f>* people = nullptr);

  // Drops leaves lying entirely farther than `radius` (xy) from `center`; returns how many.
  std::size_t pruneOutside(const Eigen::Vector2f& center, double radius);

  // Occupied voxels projected to the floor: unique xy cells (resolution grid) of occupied voxels whose z is
  // within [min_obstacle_z, max_obstacle_z] and within map_radius of the last robot position; big (pruned)
  // occupied nodes are expanded to leaf cells. Without publish_dynamic, dynamic voxels are left out.
  std::vector<Eigen::Vector2f> obstacles2d() const;
  // Centres of occupied leaf voxels (expanded) within the z band, for markers.
  std::vector<Eigen::Vector3f> occupiedVoxels() const;
  bool isOccupied(const Eigen::Vector3f& p) const;  // false when unknown or free
  std::size_t numLeaves() const { return tree_->getNumLeafNodes(); }
  std::size_t numDynamic() const { return dynamic_.size(); }
  void clear();
  const octomap::OcTree& tree() const { return *tree_; }

 private:
  template <class F> void forEachOccupiedCell(F&& f) const;
  MapParams params_;
  std::unique_ptr<octomap::OcTree> tree_;
  Eigen::Vector2f center_ = Eigen::Vector2f::Zero();
  unsigned updates_ = 0;
  struct RingCell {
    uint32_t tag = 0xFFFFFFFFu;  // key x << 16 | key y of the cell in this slot
    uint16_t seen = 0;           // scan stamp of the last ray through it (dedup)
    uint8_t clamped = 0;         // 1: its log-odds is at clamp_min (a free update is a no-op)
  };
  static constexpr std::size_t kLazyAbove = 30000;  // updates per scan above which lazy evaluation pays
  RingCell& ringCell(const octomap::OcTreeKey& k, octomap::key_type kz0);
  int ring_n_ = 0, ring_nz_ = 0;
  uint16_t scan_stamp_ = 0;
  std::vector<RingCell> ring_;                 // world-aligned ring buffer (x, y mod ring_n_, z in the band)
  std::vector<octomap::OcTreeKey> free_keys_;  // scratch: free cells of one update that may change
  std::unordered_map<octomap::OcTreeKey, double, octomap::OcTreeKey::KeyHash> dynamic_;  // key -> last hit (s)
  void decayDynamic(const octomap::KeySet& hits, double stamp, const std::vector<Eigen::Vector2f>* people,
                    UpdateStats& st);
  struct Scan;  // one update's ray-casting state (obstacle_map.cpp)
  // Casts a ray per distinct endpoint voxel of `cloud` into scan (free cells to free_keys_, hits to
  // scan.occupied when mark_endpoint); returns the number of distinct endpoints.
  std::size_t castRays(const Cloud& cloud, bool mark_endpoint, Scan& scan);
  // Applies scan's free and occupied cells to the tree; returns the free cells updated.
  std::size_t applyScan(const Scan& scan);
};

}  // namespace hf_obstacle_map
