// Planner cycle benchmark and closed-loop safety simulation (ROS-free).
// Usage: navigation_benchmark [--cycle] [--safety] [--verbose] [--cycles N] [--points N]
// Prints `key: value` lines (see docs/hf_local_planner.md).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <random>
#include <string>
#include <vector>

#include "hf_local_planner/planner.h"
#include "hf_local_planner/safety_sim.h"

using namespace hf_local_planner;

namespace {

double thread_cpu_ms() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}
double pct(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(q * v.size()))];
}

// An office-like scene of exactly n points around the robot lane: two walls, desks/pillars, clutter.
std::vector<Point2> scene(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Point2> pts;
  while (static_cast<int>(pts.size()) < n) {
    const double r = u(rng);
    if (r < 0.4) {  // walls at y = +-1.6 (10 m long)
      pts.push_back({-3.0 + 10.0 * u(rng), u(rng) < 0.5 ? 1.6 : -1.6});
    } else if (r < 0.7) {  // pillars / chair legs
      const double cx[] = {2.5, 4.0, 5.5, 1.5, 6.5};
      const double cy[] = {0.9, -0.9, 0.8, -1.0, -0.2};
      const int k = static_cast<int>(u(rng) * 5) % 5;
      const double a = 2 * M_PI * u(rng);
      pts.push_back({cx[k] + 0.2 * std::cos(a), cy[k] + 0.2 * std::sin(a)});
    } else {  // clutter behind the walls and far ahead
      const double x = -4.0 + 12.0 * u(rng), y = (u(rng) < 0.5 ? 1 : -1) * (1.7 + 3.0 * u(rng));
      pts.push_back({x, y});
    }
  }
  return pts;
}

struct Series {
  std::vector<double> ms, cpu, sampled;
  void append(const Series& o) {
    ms.insert(ms.end(), o.ms.begin(), o.ms.end());
    cpu.insert(cpu.end(), o.cpu.begin(), o.cpu.end());
    sampled.insert(sampled.end(), o.sampled.begin(), o.sampled.end());
  }
};

// `cycles` planner cycles at 20 Hz, the robot jittering around (-1, 0) at ~1 m/s among `pts`;
// goal: a target walking ahead (the goal moves 5 cm per cycle), velocity: a servo-like request.
// New obstacle data every `obstacle_every` cycles (the obstacle map publishes at 10 Hz: 2).
// people > 0: that many detected people walk through the scene (their points join every scan and their
// centres go to set_people), with nav_people_radius 0.5 m: the navigation function's extra grid.
Series series(const std::vector<Point2>& pts, bool goal, int cycles, int obstacle_every, bool force_full,
              int people = 0) {
  Series out;
  PlannerParams params;
  if (people > 0) params.nav_people_radius = 0.5;
  Planner planner{params};
  planner.setForceFullWindow(force_full);
  std::mt19937 rng(goal ? 3 : 4);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < cycles; ++i) {
    const double t = 0.05 * i;
    if (i % obstacle_every == 0) {  // a new scan: not bit-identical to the last one (the planner would keep its grids)
      std::vector<Point2> scan = pts;
      const double d = 1e-4 * ((i / obstacle_every) % 7);
      for (auto& q : scan) q.x += d;
      std::vector<Point2> centres;
      for (int k = 0; k < people; ++k) {  // 1 m/s along x, back and forth, in the corridor
        const Point2 c{1.0 + 2.5 * std::sin(0.05 * i * 0.4 + k), 0.6 - 1.2 * k / std::max(1, people - 1)};
        centres.push_back(c);
        for (int a = 0; a < 24; ++a)
          scan.push_back({c.x + 0.25 * std::cos(2 * M_PI * a / 24), c.y + 0.25 * std::sin(2 * M_PI * a / 24)});
      }
      planner.setObstacles(scan, t);
      if (people > 0) planner.setPeople(centres, t);
    }
    RobotState s;
    s.x = 0.25 * u(rng) - 1.0;
    s.y = 0.1 * u(rng);
    s.yaw = 0.2 * u(rng);
    s.v = 0.8 + 0.2 * u(rng);
    s.omega = 0.3 * u(rng);
    s.stamp = t;
    const double gx = 4.0 + 2.0 * std::sin(0.025 * i);  // 5 cm per cycle at most
    const Request r = goal ? Request::goal(gx, 0.0, t) : Request::velocity(1.0, 0.2 * u(rng), t);
    const double c0 = thread_cpu_ms();
    const PlanOutput o = planner.plan(s, r, t);
    out.cpu.push_back(thread_cpu_ms() - c0);
    out.ms.push_back(o.status.cycle_ms);
    out.sampled.push_back(o.status.sampled);
  }
  return out;
}

void cycle_benchmark(int cycles, int npoints, bool verbose) {
  const std::vector<Point2> pts = scene(npoints, 7);
  const int half = std::max(1, cycles / 2);
  const Series vel = series(pts, false, half, 2, false), goal = series(pts, true, half, 2, false);
  Series all = vel;
  all.append(goal);
  std::printf("planner_cycle_ms_median: %.3f\n", median(all.ms));
  std::printf("planner_cycle_ms_p95: %.3f\n", pct(all.ms, 0.95));
  std::printf("planner_cycle_cpu_ms_median: %.3f\n", median(all.cpu));
  std::printf("planner_cycle_ms_median_velocity_request: %.3f\n", median(vel.ms));
  std::printf("planner_cycle_ms_median_goal_request: %.3f\n", median(goal.ms));
  std::printf("planner_sampled_trajectories_median: %.0f\n", median(all.sampled));
  std::printf("planner_obstacle_points: %d\n", npoints);
  std::printf("planner_horizon_s: %.2f\n", PlannerParams().horizon);
  // worst cases: new obstacle data every cycle; and the full window searched every cycle
  Series every = series(pts, false, half, 1, false);
  every.append(series(pts, true, half, 1, false));
  std::printf("planner_cycle_ms_median_obstacles_every_cycle: %.3f\n", median(every.ms));
  std::printf("planner_cycle_cpu_ms_median_obstacles_every_cycle: %.3f\n", median(every.cpu));
  Series full = series(pts, false, half, 1, true);
  full.append(series(pts, true, half, 1, true));
  std::printf("planner_cycle_ms_median_full_window: %.3f\n", median(full.ms));
  std::printf("planner_sampled_trajectories_full_window: %.0f\n", median(full.sampled));
  // two detected people walking in the scene, goal requests (nav_people_radius: a second grid per scan)
  const Series ppl = series(pts, true, half, 2, false, 2);
  std::printf("planner_cycle_ms_median_goal_two_people: %.3f\n", median(ppl.ms));
  std::printf("planner_cycle_ms_p95_goal_two_people: %.3f\n", pct(ppl.ms, 0.95));
  if (verbose) std::printf("# cycle benchmark: %d cycles per series, %zu points\n", half, pts.size());
}

void safety(bool verbose) {
  const PlannerParams p = sim::loop_params();
  int collisions = 0, failures = 0, estops = 0;
  unsigned interventions = 0;
  double min_clear = 1e9, speed_ratio = 0, accel_ratio = 0;
  auto scs = sim::scenarios();
  for (const auto& sc : scs) {
    const sim::Result r = sim::run(sc, p);
    collisions += r.collisions;
    failures += r.success ? 0 : 1;
    estops += r.estops;
    interventions += r.interventions;
    min_clear = std::min(min_clear, r.min_clearance);
    speed_ratio = std::max(speed_ratio, r.max_speed_ratio);
    accel_ratio = std::max(accel_ratio, r.max_accel_ratio);
    std::printf("safety_scenario_%s: collisions=%d min_clearance_m=%.3f max_speed_ratio=%.3f max_accel_ratio=%.3f "
                "estops=%u interventions=%u final=(%.2f,%.2f) final_v=%.2f %s (expect %s)\n",
                r.name.c_str(), r.collisions, r.min_clearance, r.max_speed_ratio, r.max_accel_ratio, r.estops,
                r.interventions, r.final_x, r.final_y, r.final_v,
                r.success ? "ok" : "FAILED", sim::expect_name(sc.expect).c_str());
  }
  // The same scenarios in the ablation 'passthrough' (w/o path planning) with the e-stop on.
  PlannerParams pt = p;
  pt.mode = PlannerMode::PASSTHROUGH;
  int pt_collisions = 0;
  double pt_min_clear = 1e9;
  for (const auto& sc : scs) {
    const sim::Result r = sim::run(sc, pt);
    pt_collisions += r.collisions;
    pt_min_clear = std::min(pt_min_clear, r.min_clearance);
    if (verbose)
      std::printf("# passthrough %s: collisions=%d min_clearance=%.3f estops=%u\n", r.name.c_str(), r.collisions,
                  r.min_clearance, r.estops);
  }
  // The same scenarios with a noisy lidar (2 cm std-dev per point, 20 % of the points dropped).
  int noisy_collisions = 0, noisy_failures = 0;
  double noisy_min_clear = 1e9;
  for (auto sc : scs) {
    sc.noise = 0.02;
    sc.dropout = 0.2;
    const sim::Result r = sim::run(sc, p);
    noisy_collisions += r.collisions;
    noisy_failures += r.success ? 0 : 1;
    noisy_min_clear = std::min(noisy_min_clear, r.min_clearance);
    if (verbose)
      std::printf("# noisy %s: collisions=%d min_clearance=%.3f %s\n", r.name.c_str(), r.collisions, r.min_clearance,
                  r.success ? "ok" : "FAILED");
  }
  std::printf("safety_scenarios: %zu\n", scs.size());
  std::printf("safety_collisions: %d\n", collisions);
  std::printf("safety_min_clearance_m: %.3f\n", min_clear);
  std::printf("safety_margin_m: %.3f\n", p.safety_margin);
  std::printf("safety_max_speed_ratio: %.3f\n", speed_ratio);
  std::printf("safety_max_accel_ratio: %.3f\n", accel_ratio);
  std::printf("safety_estops: %d\n", estops);
  std::printf("safety_interventions: %u\n", interventions);
  std::printf("safety_scenario_failures: %d\n", failures);
  std::printf("safety_noisy_lidar_collisions: %d\n", noisy_collisions);
  std::printf("safety_noisy_lidar_min_clearance_m: %.3f\n", noisy_min_clear);
  std::printf("safety_noisy_lidar_scenario_failures: %d\n", noisy_failures);
  std::printf("passthrough_collisions: %d\n", pt_collisions);
  std::printf("passthrough_min_clearance_m: %.3f\n", pt_min_clear);
}

}  // namespace

int main(int argc, char** argv) {
  bool do_cycle = false, do_safety = false, verbose = false;
  int cycles = 2000, npoints = 5000;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--cycle")) do_cycle = true;
    else if (!std::strcmp(argv[i], "--safety")) do_safety = true;
    else if (!std::strcmp(argv[i], "--verbose")) verbose = true;
    else if (!std::strcmp(argv[i], "--cycles") && i + 1 < argc) cycles = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--points") && i + 1 < argc) npoints = std::atoi(argv[++i]);
    else {
      std::fprintf(stderr, "usage: %s [--cycle] [--safety] [--verbose] [--cycles N] [--points N]\n", argv[0]);
      return 2;
    }
  }
  if (!do_cycle && !do_safety) do_cycle = do_safety = true;
  if (cycles < 1 || npoints < 0) {
    std::fprintf(stderr, "cycles must be >= 1 and points >= 0\n");
    return 2;
  }
  if (do_cycle) cycle_benchmark(cycles, npoints, verbose);
  if (do_safety) safety(verbose);
  return 0;
}
