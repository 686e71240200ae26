#!/usr/bin/env bash
# Idempotent setup: venv + pinned dependencies + CMake path fix + colcon build, each step only
# when its inputs changed (stamps hold content hashes). Prints nothing when nothing is to do.
set -euo pipefail
CCAV_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
[ "${CCAV_VENV_OF:-$CCAV_ROOT}" = "$CCAV_ROOT" ] || unset CCAV_VENV CCAV_VENV_OF  # another checkout's venv (env.sh)
VENV="${CCAV_VENV:-$CCAV_ROOT/.venv}"
PYTHON="${CCAV_PYTHON:-python3}"
log() { printf '[ccav setup] %s\n' "$*" >&2; }

lock_hash="$(cat "$CCAV_ROOT/requirements.in" "$CCAV_ROOT/requirements.lock" "$CCAV_ROOT/scripts/fix_cmake_paths.py" | sha1sum | cut -d' ' -f1)"
if [ ! -x "$VENV/bin/python" ] || [ "$(cat "$VENV/.ccav-deps" 2>/dev/null)" != "$lock_hash" ]; then
  start=$(date +%s)
  [ -x "$VENV/bin/python" ] || { log "creating venv $VENV"; "$PYTHON" -m venv "$VENV"; }
  log "installing pinned dependencies (requirements.lock)"
  "$VENV/bin/python" -m pip install --quiet --disable-pip-version-check \
    -r "$CCAV_ROOT/requirements.in" -c "$CCAV_ROOT/requirements.lock"
  "$VENV/bin/python" "$CCAV_ROOT/scripts/fix_cmake_paths.py" "$VENV"
  rm -f "$CCAV_ROOT/ccav_ws/install/.ccav-src"  # new underlay: rebuild the overlay
  echo "$lock_hash" > "$VENV/.ccav-deps"
  log "dependencies ready in $(( $(date +%s) - start )) s"
fi

# The `ccav` entry point in the venv: sets the environment, then runs the CLI.
shim="$VENV/bin/ccav"
if [ ! -x "$shim" ] || ! grep -qF "CCAV_ROOT=\"$CCAV_ROOT\"" "$shim"; then
  cat > "$shim" <<SHIM
#!/usr/bin/env bash
export CCAV_ROOT="$CCAV_ROOT"
. "\$CCAV_ROOT/scripts/env.sh"
exec python -m ccav_bringup.cli "\$@"
SHIM
  chmod +x "$shim"
fi

# Nothing more to do when no entry of ccav_ws/src changed (ctime: any write, rename, addition
# or removal; the caches aside) since a run found it built and compiled: that saves every
# ./ccav the hashing below (~50 ms). A run that hashes marks the time it began, once done.
checked="$CCAV_ROOT/ccav_ws/install/.ccav-checked"
if [ -f "$checked" ] && [ -f "$CCAV_ROOT/ccav_ws/install/.ccav-src" ] && [ -z "$(find "$CCAV_ROOT/ccav_ws/src" \( -name __pycache__ -o -name .hypothesis \) -prune -o -cnewer "$checked" -print -quit)" ]; then
  exit 0
fi
mkdir -p "$CCAV_ROOT/ccav_ws/install"
checking="$(mktemp "$checked.XXXXXX")"
trap 'rm -f "$checking"' EXIT

# The overlay is built with --symlink-install: edits to Python modules need no rebuild; any
# other file (package.xml, setup.py, CMakeLists.txt, .msg, YAML) and any added or removed
# file does.
src_hash="$(cd "$CCAV_ROOT/ccav_ws/src" && {
  find . -type f ! -path '*/__pycache__/*' ! -path '*/.hypothesis/*' ! -name '*.pyc' | LC_ALL=C sort
  find . -type f ! -path '*/__pycache__/*' ! -path '*/.hypothesis/*' ! -name '*.pyc' \( ! -name '*.py' -o -name setup.py \) -print0 \
    | LC_ALL=C sort -z | xargs -0 -r sha1sum
} | sha1sum | cut -d' ' -f1)"
if [ "$(cat "$CCAV_ROOT/ccav_ws/install/.ccav-src" 2>/dev/null)" != "$src_hash" ]; then
  start=$(date +%s)
  log "building ccav_ws with colcon"
  (
    export CCAV_ROOT
    unset COLCON_PREFIX_PATH CCAV_OVERLAY
    # shellcheck disable=SC1091
    . "$CCAV_ROOT/scripts/env.sh"
    cd "$CCAV_ROOT/ccav_ws" && mkdir -p log
    colcon --log-base log build --symlink-install --event-handlers console_cohesion- summary- \
      --cmake-args -DPython3_EXECUTABLE="$VENV/bin/python" -DBUILD_TESTING=OFF >"$CCAV_ROOT/ccav_ws/log/build.out" 2>&1 \
      || { cat "$CCAV_ROOT/ccav_ws/log/build.out" >&2; log "colcon build failed"; exit 1; }
  )
  echo "$src_hash" > "$CCAV_ROOT/ccav_ws/install/.ccav-src"
  log "workspace built in $(( $(date +%s) - start )) s"
fi

# numba's cache (cache=True) keys a compiled function by its own file: one that calls compiled
# functions of other modules would keep their old code after they change. So every cached
# function is dropped whenever any Python source changed, and the nodes' kernels are compiled
# again here (ccav_core.precompile), not by a node at its first map.
py_hash="$(cd "$CCAV_ROOT/ccav_ws/src" && find . -name '*.py' ! -path '*/__pycache__/*' -print0 \
  | LC_ALL=C sort -z | xargs -0 -r sha1sum | sha1sum | cut -d' ' -f1)"
if [ "$(cat "$CCAV_ROOT/ccav_ws/install/.ccav-py" 2>/dev/null)" != "$py_hash" ]; then
  find "$CCAV_ROOT/ccav_ws/src" -path '*/__pycache__/*' \( -name '*.nbi' -o -name '*.nbc' \) -delete
  log "compiling the numba kernels"
  (
    export CCAV_ROOT
    # shellcheck disable=SC1091
    . "$CCAV_ROOT/scripts/env.sh"
    "$VENV/bin/python" -m ccav_core.precompile >"$CCAV_ROOT/ccav_ws/log/precompile.out" 2>&1
  ) || { cat "$CCAV_ROOT/ccav_ws/log/precompile.out" >&2; log "precompile failed"; exit 1; }
  log "$(tail -1 "$CCAV_ROOT/ccav_ws/log/precompile.out")"
  echo "$py_hash" > "$CCAV_ROOT/ccav_ws/install/.ccav-py"
fi
mv -f "$checking" "$checked"
