#!/usr/bin/env bash
# The fault-injection suite (docs/reliability.md): every case on the simulator through ROS, one table row per
# case, ending "N passed, N failed". Each case starts its own master on a free localhost port.
# Usage: tests/faults/run.sh [--case NAME[,NAME...]] [--subset ci] [--seed N] [--json FILE] [--list] [-v]
set -uo pipefail
HF_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
set +u; source "$HF_ROOT/launch_scripts/env.bash"; set -u
export ROS_HOSTNAME=localhost
unset ROS_IP
exec python3 "$HF_ROOT/tests/faults/faults.py" "$@"
