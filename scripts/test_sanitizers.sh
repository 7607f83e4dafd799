#!/usr/bin/env bash
# fabl_core (the library and its tools, where every parser of files from outside lives) built with
# AddressSanitizer and UndefinedBehaviorSanitizer, and its tests run: any memory error, leak or undefined
# behaviour fails the run. The DDS packages are not part of it yet (Debian's Fast DDS 2.9 itself trips
# ASan's new-delete-type-mismatch at shutdown).
# Usage: scripts/test_sanitizers.sh [BUILD_DIR]   (default build_sanitize; needs scripts/install_deps.sh)
set -euo pipefail
cd "$(dirname "$0")/.."
dir=${1:-build_sanitize}
cmake -S fabl_core -B "$dir" -DFABL_SANITIZE=ON -DFABL_BUILD_BENCHMARKS=OFF -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build "$dir" -j 2 > "$dir/build.log" 2>&1 || { tail -40 "$dir/build.log"; exit 1; }
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
if ctest --test-dir "$dir" -j 2 --output-on-failure > "$dir/test.log" 2>&1; then rc=0; else rc=1; fi
summary=$(grep -E 'tests passed, [0-9]+ tests failed out of' "$dir/test.log" || true)
[ $rc = 0 ] || tail -60 "$dir/test.log"
echo "sanitizers (fabl_core, ASan + UBSan): $summary"
exit $rc
