// Synthetic Mid-360-like scans for tests and the benchmark: a scan pattern (the real Livox Mid-360 pattern
// from mujoco-lidar's scan_mode/mid360.npy when readable, else a generated non-repetitive pattern) ray-cast
// in a scene of an office room (box with floor and ceiling), boxes and vertical cylinders (people, pillars).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "hf_obstacle_map/cloud_filter.h"

namespace hf_obstacle_map {

struct Ray2 {
  float azimuth;    // rad, around z from +x
  float elevation;  // rad, up from the xy plane
};

// Reads an (N, 2) little-endian float32 .npy of (azimuth, elevation) rows. Throws std::runtime_error.
std::vector<Ray2> loadNpyPattern(const std::string& path);
// Non-repetitive rosette-like pattern with the Mid-360's field of view (360 deg x -7..52 deg).
std::vector<Ray2> generatedMid360Pattern(std::size_t n);
// The mujoco-lidar pattern if found ($HF_MID360_PATTERN, then $VIRTUAL_ENV/lib/python3*/site-packages/
// mujoco_lidar/scan_mode/mid360.npy), else the generated one; `source` says which.
std::vector<Ray2> defaultMid360Pattern(std::string* source);

struct SceneBox {  // axis-aligned solid box
  Eigen::Vector3f min, max;
};
struct SceneCylinder {  // vertical solid cylinder standing on the floor
  float x, y, radius, height;
};

struct Scene {
  // Room interior (the walls, floor and ceiling are the faces of this box); rays always hit it.
  Eigen::Vector3f room_min{-5.f, -4.f, 0.f}, room_max{5.f, 4.f, 2.6f};
  std::vector<SceneBox> boxes;
  std::vector<SceneCylinder> cylinders;
  // Distance along the unit direction d from o to the first hit (room faces always hit from inside).
  float cast(const Eigen::Vector3f& o, const Eigen::Vector3f& d) const;
  static Scene office();  // room with a desk, a cabinet, a pillar and a person
};

// Ray-casts `count` rays of `pattern` starting at `offset` (wrapping), from a sensor at `sensor_pos` (upright,
// scene frame), and returns points in the sensor frame. `noise_std` adds range noise (deterministic seed).
Cloud simulateScan(const Scene& scene, const std::vector<Ray2>& pattern, std::size_t offset, std::size_t count,
                   const Eigen::Vector3f& sensor_pos, float max_range = 40.f, float noise_std = 0.f,
                   unsigned seed = 1);

}  // namespace hf_obstacle_map
