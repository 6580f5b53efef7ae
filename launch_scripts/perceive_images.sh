#!/usr/bin/env bash
# Run the hf_perception pipeline (pose, face, torso embeddings) on image files:
#   launch_scripts/perceive_images.sh --out OUT.json [--param key=value ...] IMAGE...
# Needs the models prepared by launch_scripts/setup.sh (python3 -m hf_perception.prepare_models).
set -euo pipefail
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
export PATH=/usr/bin:$PATH
# shellcheck disable=SC1091
source "$HERE/env.bash" >/dev/null 2>&1 || true
# work from the sources too when the catkin workspace is not built (the core needs no ROS)
export PYTHONPATH="${PYTHONPATH:+$PYTHONPATH:}$HF_ROOT/src/10_perception/hf_perception/src:$HF_ROOT/src/00_interfaces/hf_common/src"
exec python3 -m hf_perception.cli "$@"
