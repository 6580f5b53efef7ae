#!/usr/bin/env bash
# Soak run (docs/reliability.md): follows a walking target for M minutes on the simulator, injects a random
# fault of the suite every 20-40 s (seeded), reports per fault the recovery, collisions, time stopped, and the
# memory (RSS) and CPU of every node at the start and the end.
# Usage: tests/faults/soak.sh --minutes M [--seed N] [--json FILE]
set -uo pipefail
HF_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
MIN=5; ARGS=()
while [ $# -gt 0 ]; do
  case "$1" in
    --minutes) MIN="$2"; shift 2 ;;
    -h|--help) sed -n '2,5p' "$0"; exit 0 ;;
    *) ARGS+=("$1"); shift ;;
  esac
done
set +u; source "$HF_ROOT/launch_scripts/env.bash"; set -u
export ROS_HOSTNAME=localhost
unset ROS_IP
exec python3 "$HF_ROOT/tests/faults/faults.py" --soak "$MIN" "${ARGS[@]}"
