#!/usr/bin/env bash
# The README's test command (and .ci/run): set-up, then every test of the project:
# C++ (ctest), the Python module and add-on core (pytest), the Blender tests.
set -uo pipefail
cd "$(dirname "$0")/.."
tools/setup.sh || exit 1
status=0
stage() { echo "== $1 [${SECONDS} s since the start]"; }

stage "C++ tests (ctest)"
/usr/bin/ctest --test-dir build/release --output-on-failure -j2 -LE slow || status=1

stage "Python tests (pytest)"
# The benchmark tests read ../shared/psb unpacked into build/psb (never committed); without
# ../shared they skip with a message.
if [ -d ../shared/psb ] && [ ! -f build/psb/off/1.off ]; then
  echo "unpacking ../shared/psb into build/psb"
  mkdir -p build/psb
  for f in ../shared/psb/*.tar.xz; do tar -xJf "$f" -C build/psb || status=1; done
fi
SEGTRANSFER_BIN="$PWD/build/release/bin/segtransfer" .venv/bin/python -m pytest -q \
  native/python/tests $( [ -d addon/tests ] && echo addon/tests ) || status=1

stage "Blender tests (blender_tests: Debian's Blender 3.4, then the bpy 5.0 module)"
blender --background --factory-startup --python-exit-code 1 \
  --python blender_tests/run_in_blender.py -- -q blender_tests || status=1
.venv/bin/python -m pytest -p no:cacheprovider -q blender_tests || status=1

stage "Sanitizers (build/asan, preset asan: clang, ASan + UBSan, libFuzzer; docs/reliability.md)"
# One build holds the C++ tests and the fuzz harnesses under ASan + UBSan. By default the tests
# that feed bad input through every stage run in it (labels reliability and mesh: the bad-input
# corpus, intake, the file readers); SEGTRANSFER_SANITIZE_ALL=1 builds and runs every C++ test
# there (docs/reliability.md gives the time). The harnesses run for a bounded time each.
# The corpus entries of the skeleton method are left out by default: the auto method's entry runs
# the same skeleton method on the same input (pipeline.cpp, automatic()), and each takes 15-30 s
# under the sanitizers.
sanitized_labels="" sanitized_exclude=""
if [ "${SEGTRANSFER_SANITIZE_ALL:-}" != 1 ]; then
  sanitized_labels="reliability|mesh"
  sanitized_exclude="^Entries/Corpus[.]GivesItsExpectedOutcome/[^ ]*_skeleton( |$)"
fi
# A build/asan configured by an older set-up with gcc is made again with clang.
if [ -f build/asan/CMakeCache.txt ] && ! grep -q '^CMAKE_CXX_COMPILER:.*clang' build/asan/CMakeCache.txt; then
  rm -rf build/asan
fi
# The build's targets whose whole name matches an extended regex (test_<stage>, fuzz_<harness>).
targets() { /usr/bin/cmake --build build/asan --target help 2>/dev/null | sed -n 's/^\([a-z_]*\): phony$/\1/p' | grep -xE "$1"; }
if /usr/bin/cmake --preset asan >/dev/null \
   && sanitized_tests=$(targets "test_(${sanitized_labels:-[a-z_]+})") \
   && harnesses=$(targets "fuzz_[a-z_]+" | grep -vx fuzz_all) \
   && /usr/bin/cmake --build build/asan -j2 --target $sanitized_tests $harnesses >build/asan/build.log 2>&1; then
  ASAN_OPTIONS=detect_leaks=1:strict_string_checks=1:check_initialization_order=1 \
  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    /usr/bin/ctest --test-dir build/asan --output-on-failure -j2 -LE slow \
      ${sanitized_labels:+-L "$sanitized_labels"} ${sanitized_exclude:+-E "$sanitized_exclude"} || status=1

  fuzz_seconds=$([ "${CI:-}" = true ] && echo 10 || echo 5)  # per harness; longer runs: docs/reliability.md
  fuzz=build/asan/fuzz
  mkdir -p $fuzz/findings
  for harness in $harnesses; do
    h=${harness#fuzz_}
    mkdir -p "$fuzz/corpus/$h"
    if ! build/asan/bin/$harness "$fuzz/corpus/$h" "native/fuzz/corpus/$h" \
         -max_total_time=$fuzz_seconds -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
         -artifact_prefix="$fuzz/findings/$h-" >"$fuzz/$h.log" 2>&1; then
      echo "$harness: FOUND A PROBLEM (input in $fuzz/findings/, log $fuzz/$h.log)"
      grep -E 'ERROR|finding|SUMMARY' "$fuzz/$h.log" | head -10
      status=1
    fi
    echo "$harness: $(sed -n 's/^stat::number_of_executed_units: *//p' "$fuzz/$h.log") executions in ${fuzz_seconds}s"
  done
else
  grep -E 'error|Error' build/asan/build.log 2>/dev/null | head -40
  echo "sanitizer build failed (full log: build/asan/build.log)"
  status=1
fi

stage "done"
exit $status
