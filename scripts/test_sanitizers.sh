#!/usr/bin/env bash
# The unit tests of fabl_core, fabl_dds_node and fabl_baxter_bridge built with AddressSanitizer and
# UndefinedBehaviorSanitizer (scripts/build_sanitized.sh, clang) and run: any memory error, leak or
# undefined behaviour fails the run. Every parser of outside input, the recogniser, the node's threads and
# its DDS layer, the bridge. Not in it: the workspace tests of test/ (installed executables run as
# processes, the demo, qemu, network namespaces), which scripts/test.sh runs on the ordinary build.
# Fast DDS 2.9 is Debian's, not instrumented; it frees some objects through a base pointer of another size
# at shutdown, which ASan would report as new-delete-type-mismatch, so that one check is off; and it leaks
# when it refuses a participant's security documents (scripts/lsan_suppressions.txt).
# Usage: scripts/test_sanitizers.sh   (needs scripts/install_deps.sh)
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build_sanitized.sh
build=build_sanitize
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:new_delete_type_mismatch=0
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
export LSAN_OPTIONS=suppressions=$PWD/scripts/lsan_suppressions.txt
rc=0
for pkg in fabl_core fabl_dds_node fabl_baxter_bridge; do
  if ctest --test-dir "$build/$pkg" -j 2 --output-on-failure > "$build/$pkg.test.log" 2>&1; then :; else
    rc=1
    tail -60 "$build/$pkg.test.log"
  fi
  echo "sanitizers ($pkg, ASan + UBSan): $(grep -E 'tests passed, [0-9]+ tests failed out of' "$build/$pkg.test.log" || echo 'no summary')"
done
exit $rc
