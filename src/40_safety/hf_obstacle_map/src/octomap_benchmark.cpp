// octomap_benchmark: times the obstacle map's filter and OctoMap insertion on 20k-point Mid-360-like scans
// (the real Mid-360 pattern from mujoco-lidar when found, else a generated one) in a synthetic office, with
// the robot driving through the room. Prints `name: value` lines.
//
//   rosrun hf_obstacle_map octomap_benchmark [--scans N] [--points N] [--kitti DIR_OR_BIN]
//
// --kitti adds lines for real KITTI HDL-64 scans (x y z intensity float32 .bin, sensor 1.73 m above the
// ground), e.g. $HF_ROOT/../shared/data/pointclouds/kitti_velodyne_hdl64/velodyne (skipped when absent).
#include <dirent.h>
#include <sys/stat.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "hf_obstacle_map/cloud_filter.h"
#include "hf_obstacle_map/obstacle_map.h"
#include "hf_obstacle_map/synthetic_scan.h"

using namespace hf_obstacle_map;

namespace {
double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}
double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * (v.size() - 1) + 0.5))];
}
// Thread CPU time (ms): less sensitive than wall time to other processes on a shared machine.
double cpuMs() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}
double ms(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}
Cloud loadKitti(const std::string& path) {
  Cloud c;
  std::ifstream f(path, std::ios::binary);
  float b[4];
  while (f.read(reinterpret_cast<char*>(b), sizeof(b))) c.push_back(pcl::PointXYZ(b[0], b[1], b[2]));
  c.width = static_cast<uint32_t>(c.size());
  c.height = 1;
  return c;
}
std::vector<std::string> kittiFiles(const std::string& p) {
  std::vector<std::string> out;
  struct stat st;
  if (stat(p.c_str(), &st) != 0) return out;
  if (S_ISREG(st.st_mode)) return {p};
  if (DIR* d = opendir(p.c_str())) {
    while (dirent* e = readdir(d)) {
      const std::string n = e->d_name;
      if (n.size() > 4 && n.substr(n.size() - 4) == ".bin") out.push_back(p + "/" + n);
    }
    closedir(d);
  }
  std::sort(out.begin(), out.end());
  return out;
}

struct Options {
  int scans = 60;
  std::size_t points = 20000;
  std::string kitti;
  FilterParams fp;  // defaults = config/hf_obstacle_map.yaml
  MapParams mp;
};

// false (usage printed) on a bad argument.
bool parseArgs(int argc, char** argv, Options* o) {
  o->mp.people_radius = 0.45;  // as hf_obstacle_map.yaml: the office scene's person is "detected" every scan
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--scans" && i + 1 < argc) o->scans = std::max(5, std::atoi(argv[++i]));
    else if (a == "--points" && i + 1 < argc) o->points = static_cast<std::size_t>(std::max(100, std::atoi(argv[++i])));
    else if (a == "--kitti" && i + 1 < argc) o->kitti = argv[++i];
    else if (a == "--resolution" && i + 1 < argc) o->mp.resolution = std::atof(argv[++i]);
    else if (a == "--max-ray-range" && i + 1 < argc) o->mp.max_ray_range = std::atof(argv[++i]);
    else if (a == "--map-radius" && i + 1 < argc) o->mp.map_radius = std::atof(argv[++i]);
    else if (a == "--people-radius" && i + 1 < argc) o->mp.people_radius = std::atof(argv[++i]);
    else {
      std::cerr << "usage: octomap_benchmark [--scans N] [--points N] [--kitti DIR_OR_BIN] [--resolution M]"
                   " [--max-ray-range M] [--map-radius M] [--people-radius M]\n";
      return false;
    }
  }
  // The node derives the published z band from the filter's band (see node_params.cpp).
  o->mp.min_obstacle_z = o->fp.ground_z - o->mp.resolution;
  o->mp.max_obstacle_z = o->fp.ceiling_z + o->mp.resolution;
  return true;
}

// Per-scan figures of the office run (after the warm-up scans).
struct Samples {
  std::vector<double> n_cached, c_insert, c_filter, n_free, t_filter, t_insert, t_prune, t_project, t_total, n_obst,
      n_clear, n_raw;
  std::size_t max_dynamic = 0;
};

// The robot drives along x through the office at 1 m/s (0.1 m per scan), no rotation.
Samples runOffice(const Options& o, const std::vector<Ray2>& pattern, const Scene& scene, ObstacleMap& map) {
  CloudFilter filter(o.fp);
  Eigen::Isometry3f base_T_sensor = Eigen::Isometry3f::Identity();
  base_T_sensor.translation() = Eigen::Vector3f(0.f, 0.f, 0.55f);
  const std::vector<Eigen::Vector2f> people{Eigen::Vector2f(1.8f, -1.0f)};  // Scene::office()'s person
  Samples r;
  std::size_t offset = 0;
  const int warmup = 3;
  for (int s = 0; s < o.scans + warmup; ++s) {
    const Eigen::Vector3f base(-3.0f + 0.1f * s, -0.5f, 0.f);
    Cloud raw = simulateScan(scene, pattern, offset, o.points, base + base_T_sensor.translation(), 40.f, 0.01f, s + 1);
    offset += o.points;
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = cpuMs();
    Cloud obst, clear;
    filter.apply(raw, base_T_sensor, obst, &clear);
    // base_link -> odom is a pure translation here; the node uses pcl::transformPointCloud with the tf.
    for (auto& p : obst.points) { p.x += base.x(); p.y += base.y(); }
    for (auto& p : clear.points) { p.x += base.x(); p.y += base.y(); }
    const double f_ms = ms(t0);
    const double c1 = cpuMs();
    const UpdateStats st =
        map.update(obst, &clear, base + base_T_sensor.translation(), base.head<2>(), 0.1 * s, &people);
    r.max_dynamic = std::max(r.max_dynamic, st.dynamic_voxels);
    const double c2 = cpuMs();
    const auto t2 = std::chrono::steady_clock::now();
    const auto obstacles = map.obstacles2d();
    const double p_ms = ms(t2);
    if (s < warmup) continue;
    r.t_filter.push_back(f_ms);
    r.c_filter.push_back(c1 - c0);
    r.c_insert.push_back(c2 - c1 - st.prune_ms);  // insert only (prune runs inside update every N scans)
    r.t_insert.push_back(st.insert_ms);
    r.n_free.push_back(static_cast<double>(st.free_cells));
    r.n_cached.push_back(static_cast<double>(st.free_cells_cached));
    r.t_prune.push_back(st.prune_ms);
    r.t_project.push_back(p_ms);
    r.t_total.push_back(ms(t0));
    r.n_obst.push_back(static_cast<double>(obst.size()));
    r.n_clear.push_back(static_cast<double>(clear.size()));
    r.n_raw.push_back(static_cast<double>(raw.size()));
  }
  return r;
}

void printOffice(const Options& o, const std::string& source, const Samples& r, const ObstacleMap& map) {
#ifdef NDEBUG
  const char* build = "Release";
#else
  const char* build = "Debug (timings not representative)";
#endif
  std::printf("octomap_benchmark_build: %s\n", build);
  if (FILE* f = std::fopen("/proc/loadavg", "r")) {  // the machine may be shared: say how busy it was
    double l1 = 0;
    if (std::fscanf(f, "%lf", &l1) == 1) std::printf("octomap_benchmark_loadavg_1min: %.2f\n", l1);
    std::fclose(f);
  }
  std::printf("octomap_scan_pattern: %s\n", source.c_str());
  std::printf("octomap_scans: %d\n", o.scans);
  std::printf("octomap_scan_points_median: %.0f\n", median(r.n_raw));
  std::printf("octomap_filtered_obstacle_points_median: %.0f\n", median(r.n_obst));
  std::printf("octomap_filtered_clearing_points_median: %.0f\n", median(r.n_clear));
  std::printf("octomap_resolution_m: %.3f\n", o.mp.resolution);
  std::printf("octomap_max_ray_range_m: %.2f\n", o.mp.max_ray_range);
  std::printf("octomap_free_cells_updated_median: %.0f\n", median(r.n_free));
  std::printf("octomap_free_cells_skipped_clamped_median: %.0f\n", median(r.n_cached));
  std::printf("filter_ms_median: %.3f\n", median(r.t_filter));
  std::printf("octomap_insert_ms_median: %.3f\n", median(r.t_insert));
  std::printf("filter_cpu_ms_median: %.3f\n", median(r.c_filter));
  std::printf("octomap_insert_cpu_ms_median: %.3f\n", median(r.c_insert));
  std::printf("octomap_insert_ms_p90: %.3f\n", percentile(r.t_insert, 0.9));
  double prune_sum = 0.0, prune_max = 0.0;
  for (double t : r.t_prune) { prune_sum += t; prune_max = std::max(prune_max, t); }
  std::printf("octomap_prune_every_scans: %d\n", o.mp.prune_every);
  std::printf("octomap_prune_ms_mean_per_scan: %.3f\n", r.t_prune.empty() ? 0.0 : prune_sum / r.t_prune.size());
  std::printf("octomap_prune_ms_max: %.3f\n", prune_max);
  std::printf("octomap_projection_ms_median: %.3f\n", median(r.t_project));
  std::printf("octomap_total_ms_median: %.3f\n", median(r.t_total));
  std::printf("octomap_people_radius_m: %.2f\n", o.mp.people_radius);
  std::printf("octomap_dynamic_voxels_max: %zu\n", r.max_dynamic);
  std::printf("octomap_leaves: %zu\n", map.numLeaves());
  std::printf("octomap_obstacle_cells_2d: %zu\n", map.obstacles2d().size());
}

// Reference: OctoMap's plain insertPointCloud of the unfiltered 20k-point scan (no voxel grid, ground and
// ceiling hits inserted as obstacles) into a fresh tree, discretised.
void printUnfilteredReference(const Options& o, const std::vector<Ray2>& pattern, const Scene& scene) {
  std::vector<double> t_raw;
  for (int s = 0; s < std::min(o.scans, 20); ++s) {
    octomap::OcTree tree(o.mp.resolution);
    Cloud raw = simulateScan(scene, pattern, s * o.points, o.points, Eigen::Vector3f(0.f, -0.5f, 0.55f));
    octomap::Pointcloud pc;
    for (const auto& p : raw.points) pc.push_back(p.x, p.y - 0.5f, p.z + 0.55f);
    const auto t0 = std::chrono::steady_clock::now();
    tree.insertPointCloud(pc, octomap::point3d(0.f, -0.5f, 0.55f), o.mp.max_ray_range, false, true);
    t_raw.push_back(ms(t0));
  }
  std::printf("octomap_insert_unfiltered_ms_median: %.3f\n", median(t_raw));
}

void printKitti(const Options& o) {
  const auto files = kittiFiles(o.kitti);
  if (files.empty()) {
    std::printf("kitti: skipped (no .bin under %s)\n", o.kitti.c_str());
    return;
  }
  ObstacleMap kmap(o.mp);
  Eigen::Isometry3f k_base_T_sensor = Eigen::Isometry3f::Identity();
  k_base_T_sensor.translation() = Eigen::Vector3f(0.f, 0.f, 1.73f);
  FilterParams kfp = o.fp;
  kfp.footprint_radius = 1.0;  // a car
  kfp.body_height = 1.6;
  kfp.ceiling_z = 2.5;
  CloudFilter kfilter(kfp);
  std::vector<double> kf, ki, kn;
  for (const auto& file : files) {
    Cloud raw = loadKitti(file);
    const auto t0 = std::chrono::steady_clock::now();
    Cloud obst, clear;
    kfilter.apply(raw, k_base_T_sensor, obst, &clear);
    kf.push_back(ms(t0));
    kmap.clear();
    ki.push_back(kmap.update(obst, &clear, k_base_T_sensor.translation(), Eigen::Vector2f::Zero()).insert_ms);
    kn.push_back(static_cast<double>(raw.size()));
  }
  std::printf("kitti_scans: %zu\n", files.size());
  std::printf("kitti_scan_points_median: %.0f\n", median(kn));
  std::printf("kitti_filter_ms_median: %.3f\n", median(kf));
  std::printf("kitti_octomap_insert_ms_median: %.3f\n", median(ki));
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  if (!parseArgs(argc, argv, &o)) return 2;
  std::string source;
  const std::vector<Ray2> pattern = defaultMid360Pattern(&source);
  const Scene scene = Scene::office();
  ObstacleMap map(o.mp);
  const Samples r = runOffice(o, pattern, scene, map);
  printOffice(o, source, r, map);
  printUnfilteredReference(o, pattern, scene);
  if (!o.kitti.empty()) printKitti(o);
  return 0;
}
