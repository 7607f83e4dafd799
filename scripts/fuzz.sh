#!/usr/bin/env bash
# Fuzzes every parser of outside input with libFuzzer: model, layout, node parameter and task files, the
# generic manifest and CSV, the MSR, Baxter and CAD-60 readers, and a skeleton message as CDR bytes off
# the wire. Builds fabl_core, fabl_idl, fabl_dds_node and fabl_baxter_bridge with clang, AddressSanitizer,
# UndefinedBehaviorSanitizer and fuzzer coverage (scripts/build_sanitized.sh, in build_sanitize/), then runs
# each target for a bounded time from its seed corpus (<package>/fuzz/corpus/<target>/, plus the shipped
# config files where they are of the target's kind). An input that crashes, leaks, trips a sanitizer,
# lets an exception other than the library's own error escape, takes more than 10 s or 2 GiB is a
# finding: it is kept in build_sanitize/runs/<target>/artifacts/ and the script exits 1. Turn every finding
# into a regression test (fabl_core/test/test_untrusted_inputs.cpp and its kin) before fixing it.
# Usage: scripts/fuzz.sh [SECONDS_PER_TARGET [TARGET ...]]   (default 60 s, every target; CI runs 20 s)
# Needs clang (scripts/install_deps.sh installs it).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
[ $# -gt 0 ] && shift
scripts/build_sanitized.sh
build=$PWD/build_sanitize
prefix=$build/install

# target | binary | seed folders
targets=(
  "model_file|fabl_core|fabl_core/fuzz/corpus/model_file"
  "layout_file|fabl_core|fabl_core/fuzz/corpus/layout_file fabl_core/config/layouts"
  "baxter_reader|fabl_core|fabl_core/fuzz/corpus/baxter_reader"
  "msr_reader|fabl_core|fabl_core/fuzz/corpus/msr_reader"
  "cad60_reader|fabl_core|fabl_core/fuzz/corpus/cad60_reader"
  "generic_sequence|fabl_core|fabl_core/fuzz/corpus/generic_sequence"
  "generic_manifest|fabl_core|fabl_core/fuzz/corpus/generic_manifest"
  "node_params|fabl_dds_node|fabl_dds_node/fuzz/corpus/node_params fabl_dds_node/config"
  "skeleton_message|fabl_dds_node|fabl_dds_node/fuzz/corpus/skeleton_message"
  "tracker_messages|fabl_dds_node|fabl_dds_node/fuzz/corpus/tracker_messages"
  "mcap_file|fabl_dds_node|fabl_dds_node/fuzz/corpus/mcap_file"
  "task_file|fabl_baxter_bridge|fabl_baxter_bridge/fuzz/corpus/task_file fabl_baxter_bridge/config"
)
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:allocator_may_return_null=1
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
failed=()
for entry in "${targets[@]}"; do
  IFS='|' read -r name package seeds <<<"$entry"
  if [ $# -gt 0 ] && [[ " $* " != *" $name "* ]]; then continue; fi
  run=$build/runs/$name
  mkdir -p "$run/corpus" "$run/artifacts"
  # New inputs go to the run's own corpus (the first folder); the seeds in the repository stay as they are.
  # shellcheck disable=SC2086
  if "$prefix/lib/$package/fuzz/fuzz_$name" -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=10 \
      -max_len=65536 -artifact_prefix="$run/artifacts/" -print_final_stats=1 "$run/corpus" $seeds > "$run.log" 2>&1; then
    runs=$(grep -oE 'Done [0-9]+ runs' "$run.log" | grep -oE '[0-9]+' || echo "?")
    cov=$(grep -oE 'cov: [0-9]+' "$run.log" | tail -1 | grep -oE '[0-9]+' || echo "?")
    echo "[fuzz] $name: $runs inputs in ${seconds} s, coverage $cov edges, no finding"
  else
    failed+=("$name")
    echo "[fuzz] $name: FINDING (log $run.log, input in $run/artifacts/):"
    grep -E 'ERROR|fuzz:|SUMMARY|runtime error' "$run.log" | head -5 | sed 's/^/    /'
  fi
done
if [ ${#failed[@]} -gt 0 ]; then
  echo "[fuzz] findings in: ${failed[*]}" >&2
  exit 1
fi
echo "[fuzz] every target ran ${seconds} s without a finding"
