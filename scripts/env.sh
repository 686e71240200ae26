# shellcheck shell=bash
# The CCAV runtime environment: venv as the ROS underlay, the colcon overlay on top.
# Sourced by ./ccav and by the `ccav` entry point in the venv; expects CCAV_ROOT to be set.
: "${CCAV_ROOT:?CCAV_ROOT must be set before sourcing env.sh}"
# The venv: the user's CCAV_VENV, else this checkout's (CCAV_VENV_OF names the checkout that
# chose it, so another checkout's ./ccav run from this shell does not take it for its own).
[ "${CCAV_VENV_OF:-$CCAV_ROOT}" = "$CCAV_ROOT" ] || unset CCAV_VENV CCAV_VENV_OF
if [ -z "${CCAV_VENV:-}" ]; then export CCAV_VENV="$CCAV_ROOT/.venv" CCAV_VENV_OF="$CCAV_ROOT"; fi
export VIRTUAL_ENV="$CCAV_VENV"
export PATH="$CCAV_VENV/bin:$PATH"
case ":${AMENT_PREFIX_PATH:-}:" in *":$CCAV_VENV:"*) ;; *) export AMENT_PREFIX_PATH="$CCAV_VENV${AMENT_PREFIX_PATH:+:$AMENT_PREFIX_PATH}";; esac
case ":${CMAKE_PREFIX_PATH:-}:" in *":$CCAV_VENV:"*) ;; *) export CMAKE_PREFIX_PATH="$CCAV_VENV${CMAKE_PREFIX_PATH:+:$CMAKE_PREFIX_PATH}";; esac
# DDS stays on loopback unless the user explicitly chose otherwise (README: "Multi-host use").
export ROS_AUTOMATIC_DISCOVERY_RANGE="${ROS_AUTOMATIC_DISCOVERY_RANGE:-LOCALHOST}"
export RMW_IMPLEMENTATION="${RMW_IMPLEMENTATION:-rmw_fastrtps_cpp}"
# The ROS wheels' libraries on the loader path, where their bootstrapper
# (ros_wheels_bootstrapper.pth) would put them by starting every Python process twice.
for _ccav_libs in "$CCAV_VENV/lib" "$CCAV_VENV"/lib/python3.*/site-packages/ros_*.libs; do
  [ -d "$_ccav_libs" ] || continue
  case ":${LD_LIBRARY_PATH:-}:" in *":$_ccav_libs:"*) ;; *) export LD_LIBRARY_PATH="$_ccav_libs${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}";; esac
done
unset _ccav_libs
export _ROS_WHEELS_BOOTSTRAP_COMPLETE=1
# colcon's local_setup runs Python to order its commands (~50 ms): sourced once per build into
# an environment (CCAV_OVERLAY: the checkout and its build's source hash).
_ccav_overlay=
read -r _ccav_overlay 2>/dev/null < "$CCAV_ROOT/ccav_ws/install/.ccav-src" || :
_ccav_overlay="$CCAV_ROOT:$_ccav_overlay"
if [ -f "$CCAV_ROOT/ccav_ws/install/local_setup.bash" ] && [ "${CCAV_OVERLAY:-}" != "$_ccav_overlay" ]; then
  case $- in *u*) _ccav_nounset=1; set +u;; *) _ccav_nounset=;; esac  # colcon's scripts need it off
  # shellcheck disable=SC1091
  . "$CCAV_ROOT/ccav_ws/install/local_setup.bash"
  [ -n "$_ccav_nounset" ] && set -u
  unset _ccav_nounset
  export CCAV_OVERLAY="$_ccav_overlay"
fi
unset _ccav_overlay
