#!/usr/bin/env bash
# All hf_perception benchmarks (prints their figures). Latency needs nothing; detection, faces and torso use
# $HF_ROOT/../shared/data and say "skipped" when it is absent. Run on an otherwise idle machine for timings.
set -uo pipefail
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
export PATH=/usr/bin:$PATH
# shellcheck disable=SC1091
source "$HERE/../../launch_scripts/env.bash" >/dev/null
rc=0
for b in perception_latency perception_detection perception_faces perception_torso reid_market perception_node_rate; do
  echo "=== $b"
  python3 "$HERE/$b.py" || rc=1
done
exit $rc
