# Source this file to use the workspace: the venv with ROS 2 Jazzy, the colcon install space,
# and DDS kept on this machine.  Usage: source scripts/env.sh
_bb_flags="$-"
set +u  # the activate and colcon setup scripts read unset variables
_bb_root="$(cd "$(dirname "${BASH_SOURCE[0]:-$0}")/.." && pwd)"
# shellcheck disable=SC1091
source "$_bb_root/.venv/bin/activate"
export AMENT_PREFIX_PATH="$_bb_root/.venv${AMENT_PREFIX_PATH:+:$AMENT_PREFIX_PATH}"
export CMAKE_PREFIX_PATH="$_bb_root/.venv${CMAKE_PREFIX_PATH:+:$CMAKE_PREFIX_PATH}"
if [ -f "$_bb_root/install/setup.bash" ]; then
  # shellcheck disable=SC1091
  source "$_bb_root/install/setup.bash"
fi
export ROS_AUTOMATIC_DISCOVERY_RANGE="${ROS_AUTOMATIC_DISCOVERY_RANGE:-LOCALHOST}"
export BRAKE_BENCH_ROOT="$_bb_root"
# `brake-bench` on the PATH (colcon puts the console script under install/brake_bench/lib/, as `ros2 run` expects).
case ":$PATH:" in *":$_bb_root/scripts:"*) ;; *) export PATH="$_bb_root/scripts:$PATH" ;; esac
# The CEA's small dense matrices run ~10x slower with threaded BLAS on this 2-core machine full of processes.
export OPENBLAS_NUM_THREADS="${OPENBLAS_NUM_THREADS:-1}"
case "$_bb_flags" in *u*) set -u ;; esac
unset _bb_root _bb_flags
