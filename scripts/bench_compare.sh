#!/usr/bin/env bash
# Compares Google Benchmark binaries (e.g. a committed build and an experiment build of bench_fabl) on
# this shared, noisy machine: R rounds, each running every binary once in turn with the same filter, then
# the minimum and the median per benchmark and binary. Alternating the binaries spreads the machine's slow
# moments over all of them; the minimum is the figure least disturbed by other tenants.
# Usage: scripts/bench_compare.sh ROUNDS FILTER BINARY [BINARY ...]
#   e.g. scripts/bench_compare.sh 8 'pyramid_model/1$' /tmp/bench_before build/fabl_core/bench_fabl
set -euo pipefail
if [ $# -lt 3 ]; then
  sed -n '2,7p' "$0" | sed 's/^# \{0,1\}//'
  exit 2
fi
rounds=$1 filter=$2
shift 2
for r in $(seq "$rounds"); do
  for b in "$@"; do
    "$b" --benchmark_filter="$filter" --benchmark_min_time=0.3 2>/dev/null |
      awk -v b="$b" '$2 ~ /^[0-9.]+$/ && $3 ~ /^(ns|us|ms)$/ {f = $3 == "us" ? 1e3 : $3 == "ms" ? 1e6 : 1; print b, $1, $2 * f}'
  done
  echo "round $r of $rounds done" >&2
done | /usr/bin/python3 -c '
import collections, statistics, sys
runs = collections.defaultdict(list)
for line in sys.stdin:
    binary, name, ns = line.split()
    runs[(name, binary)].append(float(ns))
for (name, binary), v in sorted(runs.items()):
    print(f"{name:56s} {binary:40s} min {min(v):8.0f} ns  median {statistics.median(v):8.0f} ns  ({len(v)} runs)")
'
