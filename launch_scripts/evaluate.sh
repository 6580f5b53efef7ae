#!/usr/bin/env bash
# The paper's evaluation (Table results) in simulation, all cores in process and in lockstep.
#   launch_scripts/evaluate.sh --condition markers|courses|markers,courses \
#       --variants ours,wo_reid,wo_motion,wo_torso,wo_face,wo_visualservo,wo_pathplanning \
#       --trials N --seed S --world NAME --mode sensor|rendered --jobs J [--ray ADDRESS|local] --out DIR
# Writes DIR/results.json, DIR/table.md (beside the paper's numbers), DIR/trials.jsonl and plots.
# Defaults: both conditions, all 7 variants, the paper's 75 / 15 trials, every world, sensor mode,
# one job per CPU core, DIR=eval_output. --ray: every trial as a Ray task (local: a cluster of --jobs CPUs
# for this run). See docs/evaluation.md.
set -euo pipefail
HF_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
case "${1:-}" in -h|--help) sed -n '2,9p' "$0"; exit 0 ;; esac
if [ ! -f "$HF_ROOT/devel/setup.bash" ] || [ ! -x "$HF_ROOT/.venv/bin/python3" ]; then
  echo "evaluate.sh: workspace not set up; running launch_scripts/setup.sh first" >&2
  "$HF_ROOT/launch_scripts/setup.sh"
fi
export PATH=/usr/bin:$PATH
# shellcheck disable=SC1091
set +u; source "$HF_ROOT/launch_scripts/env.bash"; set -u
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 MKL_NUM_THREADS=1
exec nice -n 5 python3 -m hf_evaluation.cli "$@"
