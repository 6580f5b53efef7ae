# source launch_scripts/env.bash  -> this shell gets the workspace, the venv and the ROS variables.
HF_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export HF_ROOT
source "$HF_ROOT/catkin_ws_config/env.bash"
if [ -f "$HF_ROOT/devel/setup.bash" ]; then
  # catkin's setup.bash resets PATH-like variables from its own cache: re-apply ours afterwards.
  source "$HF_ROOT/devel/setup.bash"
  source "$HF_ROOT/catkin_ws_config/env.bash"
else
  echo "env.bash: workspace not built yet; run launch_scripts/setup.sh" >&2
fi
