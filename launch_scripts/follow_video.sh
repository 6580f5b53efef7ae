#!/usr/bin/env bash
# Follow a registered person through a recorded video with the stack's own cores (no robot, no ROS master):
#   launch_scripts/follow_video.sh --input DIR|VIDEO --register REG.txt --out OUT.txt [--fps F]
#       [--variant ours|wo_reid|wo_motion|wo_face|wo_torso] [--param key=value ...] [--viz DIR]
# See docs/hf_tracking.md ("follow_video"). Needs the models prepared by launch_scripts/setup.sh.
set -eo pipefail
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
export PATH=/usr/bin:$PATH
# shellcheck disable=SC1091
source "$HERE/env.bash" >/dev/null 2>&1 || true
export OPENBLAS_NUM_THREADS="${OPENBLAS_NUM_THREADS:-1}"
# work from the sources too when the catkin workspace is not built (the cores need no ROS)
for p in 00_interfaces/hf_common 10_perception/hf_perception 20_tracking/hf_tracking 30_following/hf_following; do
  export PYTHONPATH="${PYTHONPATH:+$PYTHONPATH:}$HF_ROOT/src/$p/src"
done
exec python3 -m hf_following.follow_video "$@"
