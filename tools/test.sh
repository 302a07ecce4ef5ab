#!/usr/bin/env bash
# The README's test command (and .ci/run): set-up, then every test of the project:
# C++ (ctest), the Python module and add-on core (pytest), the Blender tests.
set -uo pipefail
cd "$(dirname "$0")/.."
tools/setup.sh || exit 1
status=0

echo "== C++ tests (ctest)"
/usr/bin/ctest --test-dir build/release --output-on-failure -j2 -LE slow || status=1

echo "== Python tests (pytest)"
SEGTRANSFER_BIN="$PWD/build/release/bin/segtransfer" .venv/bin/python -m pytest -q \
  native/python/tests $( [ -d addon/tests ] && echo addon/tests ) || status=1

echo "== Blender tests (blender_tests: Debian's Blender 3.4, then the bpy 5.0 module)"
blender --background --factory-startup --python-exit-code 1 \
  --python blender_tests/run_in_blender.py -- -q blender_tests || status=1
.venv/bin/python -m pytest -p no:cacheprovider -q blender_tests || status=1

exit $status
