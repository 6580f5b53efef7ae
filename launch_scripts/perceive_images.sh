#!/usr/bin/env bash
# Run the hf_perception pipeline (pose, face, torso embeddings) on image files:
#   launch_scripts/perceive_images.sh --out OUT.json [--param key=value ...] IMAGE...
# Needs the models prepared by launch_scripts/setup.sh (python3 -m hf_perception.prepare_models).
set -euo pipefail
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
export PATH=/usr/bin:$PATH
# shellcheck disable=SC1091
source "$HERE/env.bash" >/dev/null
exec python3 -m hf_perception.cli "$@"
