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
# The benchmark tests read ../shared/psb unpacked into build/psb (never committed); without
# ../shared they skip with a message.
if [ -d ../shared/psb ] && [ ! -f build/psb/off/1.off ]; then
  echo "unpacking ../shared/psb into build/psb"
  mkdir -p build/psb
  for f in ../shared/psb/*.tar.xz; do tar -xJf "$f" -C build/psb || status=1; done
fi
SEGTRANSFER_BIN="$PWD/build/release/bin/segtransfer" .venv/bin/python -m pytest -q \
  native/python/tests $( [ -d addon/tests ] && echo addon/tests ) || status=1

echo "== Blender tests (blender_tests: Debian's Blender 3.4, then the bpy 5.0 module)"
blender --background --factory-startup --python-exit-code 1 \
  --python blender_tests/run_in_blender.py -- -q blender_tests || status=1
.venv/bin/python -m pytest -p no:cacheprovider -q blender_tests || status=1

echo "== C++ tests under ASan + UBSan (build/asan, preset asan; docs/reliability.md)"
if /usr/bin/cmake --preset asan >/dev/null \
   && asan_tests=$(/usr/bin/cmake --build build/asan --target help 2>/dev/null | sed -n 's/^\(test_[a-z_]*\): phony$/\1/p') \
   && /usr/bin/cmake --build build/asan -j2 --target $asan_tests >build/asan/build.log 2>&1; then
  ASAN_OPTIONS=detect_leaks=1:strict_string_checks=1:check_initialization_order=1 \
  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    /usr/bin/ctest --test-dir build/asan --output-on-failure -j2 -LE slow || status=1
else
  grep -E 'error|Error' build/asan/build.log | head -40
  echo "asan build failed (full log: build/asan/build.log)"
  status=1
fi

echo "== Fuzzing (build/fuzz: clang, libFuzzer + ASan/UBSan, bounded; native/fuzz)"
fuzz_seconds=$([ "${CI:-}" = true ] && echo 20 || echo 5)  # 8 harnesses; longer runs: docs/reliability.md
if { [ -f build/fuzz/build.ninja ] \
     || CC=clang CXX=clang++ /usr/bin/cmake -S . -B build/fuzz -G Ninja \
          -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" -DSEGTRANSFER_FUZZ=ON -DSEGTRANSFER_SANITIZE=ON \
          -DSEGTRANSFER_PYTHON=OFF -DSEGTRANSFER_TESTS=OFF -DSEGTRANSFER_BENCH=OFF >/dev/null; } \
   && /usr/bin/cmake --build build/fuzz -j2 --target fuzz_all >build/fuzz/build.log 2>&1; then
  mkdir -p build/fuzz/findings
  for h in intake off obj ply seg labels_txt transfer skeleton; do
    mkdir -p "build/fuzz/corpus/$h"
    if ! build/fuzz/bin/fuzz_$h "build/fuzz/corpus/$h" "native/fuzz/corpus/$h" \
         -max_total_time=$fuzz_seconds -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
         -artifact_prefix="build/fuzz/findings/$h-" >"build/fuzz/$h.log" 2>&1; then
      echo "fuzz_$h: FOUND A PROBLEM (input in build/fuzz/findings/, log build/fuzz/$h.log)"
      grep -E 'ERROR|finding|SUMMARY' "build/fuzz/$h.log" | head -10
      status=1
    fi
    echo "fuzz_$h: $(sed -n 's/^stat::number_of_executed_units: *//p' "build/fuzz/$h.log") executions in ${fuzz_seconds}s"
  done
else
  grep -E 'error|Error' build/fuzz/build.log | head -40
  echo "fuzz build failed (full log: build/fuzz/build.log)"
  status=1
fi

exit $status
