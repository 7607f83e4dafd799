#!/usr/bin/env bash
# Builds the workspace and runs the benchmarks on the real Baxter data (skips without it).
# Usage: scripts/bench.sh [DATASETS_DIR] [Google Benchmark flags, e.g. --benchmark_filter=Classify]
set -euo pipefail
cd "$(dirname "$0")/.."
datasets="${1:-../shared/datasets}"
shift || true
scripts/build.sh >/dev/null
FABL_DATASETS="$datasets" install/fabl_core/lib/fabl_core/bench_fabl "$@"
