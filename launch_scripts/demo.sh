#!/usr/bin/env bash
# The main demo: headless simulation (rendered mode, real perception) through ROS. The target registers
# with a 360-degree turn (tracking/register action), then walks a course while an interferer crosses;
# the robot follows. Writes a report folder:
#   metrics.json (results.json metric names), paths.png (robot/target/interferer over the map),
#   timeline.png (state / camera / similarity), cameras.png (both cameras right after the registration), run.bag (the run, with the annotated camera images; no /clock:
#   replay it with replay.launch stack:=false, docs/setup.md), status.json, launch.log
# Usage: launch_scripts/demo.sh [--out DIR] [--world NAME] [--seed N] [--mode rendered|sensor]
#                               [--condition courses|markers] [--timeout S] [--registration S] [--record-images] [--no-setup]
#   --record-images: also the raw camera images (large: ~200 MB per minute)
set -euo pipefail
HF_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
OUT=demo_output WORLD=office_a SEED=3 MODE=rendered CONDITION=courses TIMEOUT=900 RECORD_IMAGES=false REG=20 SKIP_SETUP=0
while [ $# -gt 0 ]; do
  case "$1" in
    --out) OUT="$2"; shift 2 ;;
    --world) WORLD="$2"; shift 2 ;;
    --seed) SEED="$2"; shift 2 ;;
    --mode) MODE="$2"; shift 2 ;;
    --condition) CONDITION="$2"; shift 2 ;;
    --timeout) TIMEOUT="$2"; shift 2 ;;
    --registration) REG="$2"; shift 2 ;;
    --record-images) RECORD_IMAGES=true; shift ;;
    --setup) shift ;;                     # kept for compatibility: set-up always runs
    --no-setup) SKIP_SETUP=1; shift ;;
    -h|--help) sed -n '2,10p' "$0"; exit 0 ;;
    *) echo "demo.sh: unknown option '$1' (try --help)" >&2; exit 2 ;;
  esac
done
die() { echo "demo.sh: ERROR: $*" >&2; exit 1; }
case "$MODE" in rendered|sensor) ;; *) die "--mode must be rendered or sensor, not '$MODE'" ;; esac
case "$CONDITION" in courses|markers) ;; *) die "--condition must be courses or markers" ;; esac

# Always run the (idempotent, ~10 s when nothing changed) set-up: a stale build after a pull would run old
# binaries against new parameter files. --no-setup skips it.
if [ "$SKIP_SETUP" = 1 ]; then
  echo "[demo] 1/3 set-up: skipped (--no-setup)"
else
  echo "[demo] 1/3 set-up: launch_scripts/setup.sh (first run: several minutes; then seconds)"
  "$HF_ROOT/launch_scripts/setup.sh" || die "launch_scripts/setup.sh failed (see above)"
fi
PKGS="hf_sim hf_perception hf_tracking hf_following hf_visual_servo hf_obstacle_map hf_local_planner hf_evaluation hf_bringup"
export PATH=/usr/bin:$PATH
set +u; source "$HF_ROOT/launch_scripts/env.bash"; set -u
# the demo's master and nodes on the loopback interface only (a ROS 1 master has no authentication)
export ROS_HOSTNAME=localhost
unset ROS_IP

for pkg in $PKGS; do
  rospack find "$pkg" >/dev/null 2>&1 || die "ROS package $pkg not found: is the workspace built (launch_scripts/setup.sh)?"
done
[ -f "$(rospack find hf_bringup)/launch/sim.launch" ] || die "hf_bringup/launch/sim.launch missing (hf_sim's launch file)"
python3 -c "from hf_sim.world import load_world; load_world('$WORLD')" 2>/tmp/hf_demo_world.$$ || {
  cat /tmp/hf_demo_world.$$ >&2; rm -f /tmp/hf_demo_world.$$; die "world '$WORLD' cannot be loaded"; }
rm -f /tmp/hf_demo_world.$$

mkdir -p "$OUT"
OUT="$(cd "$OUT" && pwd)"
rm -f "$OUT"/metrics.json "$OUT"/status.json "$OUT"/run.bag "$OUT"/run.bag.active
# own master on a free port: never clash with another ROS session on this machine
PORT=$(python3 -c 'import socket; s=socket.socket(); s.bind(("localhost", 0)); print(s.getsockname()[1]); s.close()')
export ROS_MASTER_URI="http://localhost:$PORT"
export ROS_LOG_DIR="$OUT/ros_log"
echo "[demo] 2/3 running: world $WORLD, seed $SEED, $MODE mode, condition $CONDITION (master :$PORT, limit ${TIMEOUT}s)"
START=$(date +%s)
set +e
timeout --signal=INT --kill-after=30 "$TIMEOUT" \
  roslaunch -p "$PORT" --no-summary hf_bringup demo.launch out:="$OUT" world:="$WORLD" seed:="$SEED" \
  mode:="$MODE" condition:="$CONDITION" timeout:="$TIMEOUT" record_images:="$RECORD_IMAGES" \
  registration_time:="$REG" > "$OUT/launch.log" 2>&1 &
LPID=$!
# visible progress: the demo's own lines and every error, while the log keeps everything
tail -n +1 -F --pid=$LPID "$OUT/launch.log" 2>/dev/null \
  | grep --line-buffered -E '^\[(run|demo|registration)|ERROR|FATAL|FAILED|Traceback|RLException|CONTACT' &
wait $LPID
RC=$?
sleep 1
set -e
WALL=$(( $(date +%s) - START ))
echo
echo "[demo] 3/3 report ($WALL s)"
if [ "$RC" = 124 ]; then
  echo "demo.sh: ERROR: the run did not finish within ${TIMEOUT}s (see $OUT/launch.log)" >&2
fi
if [ -f "$OUT/status.json" ] && python3 -c "import json,sys; sys.exit(0 if json.load(open('$OUT/status.json'))['ok'] else 1)"; then
  python3 - "$OUT" <<'PY'
import json, os, sys
out = sys.argv[1]
m = json.load(open(os.path.join(out, 'metrics.json')))
d = m['details']
print('  avg speed %.2f m/s, avg following distance %.2f m, obstacle distance avg %.2f / min %.2f m'
      % (d['avg_speed'], d['avg_follow_dist'], d['avg_obstacle_dist'], d['min_obstacle_dist']))
print('  collisions %d, lost %s, wrong person %s' % (d['collisions'], d['lost'], d['wrong_person']))
if 'registration_bins_covered' in d:
    print('  registration: %d/8 viewpoint bins covered (%s), %d face + %d torso samples'
          % (d['registration_bins_covered'], ', '.join(d['registration_bins']) or 'none',
             d['registration_face_samples'], d['registration_torso_samples']))
for f in ('metrics.json', 'paths.png', 'timeline.png', 'cameras.png', 'run.bag'):
    p = os.path.join(out, f)
    print('  %-13s %s' % (f, ('%d bytes' % os.path.getsize(p)) if os.path.exists(p) else 'MISSING'))
PY
  exit 0
fi
if [ -f "$OUT/status.json" ]; then
  echo "demo.sh: ERROR: $(python3 -c "import json; print(json.load(open('$OUT/status.json')).get('error', 'unknown'))")" >&2
else
  echo "demo.sh: ERROR: the demo ended without a report (roslaunch exit $RC); last lines of $OUT/launch.log:" >&2
  tail -n 25 "$OUT/launch.log" >&2
fi
exit 1
