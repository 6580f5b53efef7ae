# source launch_scripts/env.bash  -> this shell gets the workspace, the venv and the ROS variables.
HF_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export HF_ROOT
source "$HF_ROOT/catkin_ws_config/env.bash"
if [ -f "$HF_ROOT/devel/setup.bash" ]; then
  # catkin's setup files read unset variables: relax `set -u` while sourcing them, restore it after.
  case $- in *u*) _hf_nounset=1; set +u ;; *) _hf_nounset=0 ;; esac
  source "$HF_ROOT/devel/setup.bash"
  # catkin's setup.bash rebuilds PATH-like variables: re-apply ours (venv and /usr/bin first).
  source "$HF_ROOT/catkin_ws_config/env.bash"
  [ "$_hf_nounset" = 1 ] && set -u
  unset _hf_nounset
else
  echo "env.bash: workspace not built yet; run launch_scripts/setup.sh" >&2
fi
