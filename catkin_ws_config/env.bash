# Environment of the human-following workspace. Sourced by launch_scripts/env.bash; no side effects
# beyond exporting variables. HF_ROOT must be set by the caller.
# Debian's ROS 1 lives in /usr: /usr/bin must come before pyenv/conda so that catkin's CMake and
# `#!/usr/bin/env python3` nodes pick the system interpreter (through our venv).
export PATH="$HF_ROOT/.venv/bin:/usr/bin:$PATH"
export VIRTUAL_ENV="$HF_ROOT/.venv"
export ROS_HOSTNAME="${ROS_HOSTNAME:-localhost}"
export ROS_MASTER_URI="${ROS_MASTER_URI:-http://localhost:11311}"
export ROS_PYTHON_VERSION=3
[ -n "${ROSCONSOLE_FORMAT:-}" ] || export ROSCONSOLE_FORMAT='[${severity}] [${time}] [${node}]: ${message}'
export MUJOCO_GL="${MUJOCO_GL:-egl}"
export PYOPENGL_PLATFORM="${PYOPENGL_PLATFORM:-$MUJOCO_GL}"
export HF_MODEL_DIR="${HF_MODEL_DIR:-$HF_ROOT/models}"
# Keep onnxruntime / torch / OpenBLAS from oversubscribing the robot's cores.
export OMP_NUM_THREADS="${OMP_NUM_THREADS:-2}"
# filterpy's 4x4 inversions run 2-6x slower with OpenBLAS threading on a busy 2-core robot.
export OPENBLAS_NUM_THREADS="${OPENBLAS_NUM_THREADS:-1}"
# catkin_install_python() rewrites node shebangs to /usr/bin/python3 (PYTHON_EXECUTABLE): put the venv's
# site-packages on PYTHONPATH so nodes started by roslaunch/rosrun/rostest see the pip packages too.
for _hf_sp in "$HF_ROOT"/.venv/lib/python3*/site-packages; do
  case ":${PYTHONPATH:-}:" in *":$_hf_sp:"*) ;; *) export PYTHONPATH="$_hf_sp${PYTHONPATH:+:$PYTHONPATH}" ;; esac
done
unset _hf_sp
