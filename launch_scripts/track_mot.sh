#!/usr/bin/env bash
# Run the hf_tracking SORT tracker on a MOTChallenge detection file.
#   launch_scripts/track_mot.sh DET_TXT OUT_TXT [--original-sort] [--fps HZ] [--param KEY=VALUE ...]
# DET_TXT rows: frame,-1,x,y,w,h,score,...   OUT_TXT rows: frame,id,x,y,w,h,1,-1,-1,-1
# The frame rate is read from <seq>/seqinfo.ini (DET_TXT = <seq>/det/det.txt) unless --fps is given: the
# tracker's parameters are in seconds.
set -eo pipefail
if [ $# -lt 2 ]; then
  echo "usage: $0 DET_TXT OUT_TXT [--original-sort] [--fps HZ] [--param KEY=VALUE ...]" >&2
  exit 2
fi
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
source "$HERE/env.bash" >/dev/null
export OPENBLAS_NUM_THREADS="${OPENBLAS_NUM_THREADS:-1}"   # tiny Kalman matrices: threads only cost
exec python3 -m hf_tracking.mot "$@"
