#!/usr/bin/env bash
# Set-up on a fresh Debian 12 machine (as root): installs what is missing from Debian's
# packages and PyPI (into .venv), then configures and builds (build/release).
# Safe to re-run: it only does what is not done yet. Usage: tools/setup.sh [--no-build]
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)

DEBIAN_PACKAGES=(
  build-essential ninja-build cmake pkg-config
  libopenmesh-dev libeigen3-dev libboost-graph-dev libboost-iostreams-dev libtbb-dev
  libembree-dev libopenvdb-dev libnanoflann-dev nlohmann-json3-dev libcli11-dev
  libgtest-dev libgmock-dev libbenchmark-dev pybind11-dev libsuitesparse-dev
  python3 python3-dev python3-venv python3-numpy
  blender xvfb xauth clang libclang-rt-14-dev
)

log() { printf '\033[1m[setup]\033[0m %s\n' "$*" >&2; }
# pip into .venv with its chatter in a log, shown only when it fails.
pip_install() {
  if ! .venv/bin/python -m pip install -q --disable-pip-version-check "$@" >.venv/pip.log 2>&1; then
    grep -v "is ignored: it is neither" .venv/pip.log | tail -20 >&2
    log "pip install $* failed (full log: .venv/pip.log)"
    exit 1
  fi
}

missing=()
for p in "${DEBIAN_PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  log "installing Debian packages: ${missing[*]}"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}" >/dev/null
fi

# The project's Python: Debian's (the same CPython 3.11 that Blender 3.4 embeds).
PY=/usr/bin/python3
if [ ! -x .venv/bin/python ]; then
  log "creating .venv"
  $PY -m venv .venv
fi
if ! .venv/bin/python -c "import numpy, pytest, matplotlib, scipy" 2>/dev/null \
   || [ requirements.txt -nt .venv/.requirements-installed ]; then
  log "installing PyPI packages into .venv"
  pip_install -r requirements.txt
  touch .venv/.requirements-installed
fi
# The Blender 5.0 Python module for the add-on tests (requirements-blender.txt; 374 MB once).
if ! .venv/bin/python -c "import importlib.util as u, sys; sys.exit(u.find_spec('bpy') is None)" 2>/dev/null \
   || [ requirements-blender.txt -nt .venv/.requirements-blender-installed ]; then
  log "installing the bpy module into .venv"
  pip_install -r requirements-blender.txt
  touch .venv/.requirements-blender-installed
fi
# Make `import segtransfer` work in the venv from the build tree.
site=$(.venv/bin/python -c "import sysconfig; print(sysconfig.get_paths()['purelib'])")
echo "$ROOT/build/release/python" > "$site/segtransfer-build.pth"

[ "${1:-}" = "--no-build" ] && exit 0

# Debian's CMake (the newer one on PATH elsewhere may be a pyenv shim).
CMAKE=/usr/bin/cmake
[ -x "$CMAKE" ] || CMAKE=cmake
mkdir -p build
if [ ! -f build/release/build.ninja ]; then
  log "configuring build/release"
  # CMakePresets.json's `release`: Ninja, Release, unity build (docs/reliability.md, "The suite's time")
  $CMAKE --preset release \
    -DPython_EXECUTABLE="$ROOT/.venv/bin/python" ${SEGTRANSFER_CMAKE_ARGS:-} >build/configure.log 2>&1 \
    || { tail -30 build/configure.log >&2; log "configure failed (build/configure.log)"; exit 1; }
fi
log "building build/release"
if ! $CMAKE --build build/release -j"$(nproc)" >build/release/build.log 2>&1; then
  grep -E 'error|Error' build/release/build.log | head -40 >&2
  log "build failed (full log: build/release/build.log)"
  exit 1
fi
