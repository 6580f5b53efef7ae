#!/usr/bin/env bash
# Navigation benchmarks (issue 6): local planner cycle time, OctoMap insertion, closed-loop safety.
# Builds nothing: uses the Release build in devel/ (catkin build hf_local_planner hf_obstacle_map).
# Needs no data from /work/shared: every scene is generated. Prints `key: value`, one per line:
#   planner_cycle_ms_median   median planner cycle, >= 500 rollouts of 1.5 s over 5,000 obstacle points
#   octomap_insert_ms_median  hf_obstacle_map's octomap_benchmark (20k-point Mid-360-like scan)
#   safety_collisions, safety_min_clearance_m, safety_max_speed_ratio, safety_max_accel_ratio, ...
#                             closed kinematic loop over the scenarios of hf_local_planner/safety_sim
# Usage: tests/benchmarks/navigation.sh [--verbose]
set -u
HF_ROOT="${HF_ROOT:-$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)}"
if [ -f "$HF_ROOT/devel/setup.bash" ]; then
  export PATH=/usr/bin:$PATH
  # shellcheck disable=SC1091
  source "$HF_ROOT/launch_scripts/env.bash" >/dev/null 2>&1 || true
fi
find_exe() {  # package executable in the devel space (rosrun would need a master-free lookup anyway)
  local pkg="$1" exe="$2" p
  for p in "$HF_ROOT/devel/lib/$pkg/$exe" "$HF_ROOT/devel/.private/$pkg/lib/$pkg/$exe"; do
    [ -x "$p" ] && { echo "$p"; return 0; }
  done
  p="$(command -v catkin_find >/dev/null 2>&1 && catkin_find --without-underlays --libexec "$pkg" 2>/dev/null | head -1)"
  [ -n "$p" ] && [ -x "$p/$exe" ] && { echo "$p/$exe"; return 0; }
  return 1
}
status=0
nav="$(find_exe hf_local_planner navigation_benchmark)"
if [ -z "$nav" ]; then
  echo "navigation.sh: hf_local_planner/navigation_benchmark not built (catkin build hf_local_planner)" >&2
  echo "planner_cycle_ms_median: unavailable"
  status=1
else
  "$nav" --cycle "$@" || status=1
fi
octo="$(find_exe hf_obstacle_map octomap_benchmark)"
if [ -n "$octo" ]; then
  line="$("$octo" | grep '^octomap_insert_ms_median:' | head -1)"
  echo "${line:-octomap_insert_ms_median: unavailable}"
else
  echo "octomap_insert_ms_median: unavailable"
fi
if [ -n "$nav" ]; then
  "$nav" --safety "$@" || status=1
fi
exit $status
