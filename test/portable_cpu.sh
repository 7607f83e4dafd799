#!/usr/bin/env bash
# The default build runs on a CPU older than the build host's: no installed CMake file carries
# -march=native, and under qemu-x86_64 -cpu Westmere (SSE4.2, no AVX) `fabl --version`,
# `fabl_dds_node --help` and a Baxter evaluation run, with the accuracy of the native run.
# Usage: portable_cpu.sh INSTALL_ROOT [DATASETS]    exit 77: skipped (no qemu-x86_64)
set -uo pipefail
install_root=$(cd "$1" && pwd)
datasets=${2:-${FABL_DATASETS:-}}
fabl="$install_root/fabl_core/bin/fabl"
node="$install_root/fabl_dds_node/bin/fabl_dds_node"
fail() { echo "portable_cpu: FAILED: $*" >&2; exit 1; }

if grep -rl -- '-march=native' "$install_root"/*/lib/cmake "$install_root"/*/share/*/cmake 2>/dev/null; then
  fail "the installed CMake files above carry -march=native"
fi
echo "portable_cpu: no installed CMake file carries -march=native"

qemu=$(command -v qemu-x86_64 || true)
if [ -z "$qemu" ]; then echo "portable_cpu: skipped: qemu-x86_64 not installed (Debian: qemu-user)"; exit 77; fi
emulated() { "$qemu" -cpu Westmere "$@"; }

version=$(emulated "$fabl" --version) || fail "fabl --version under qemu -cpu Westmere (exit $?)"
echo "portable_cpu: fabl --version on Westmere: $version"
emulated "$node" --help > /dev/null || fail "fabl_dds_node --help under qemu -cpu Westmere (exit $?)"
echo "portable_cpu: fabl_dds_node --help on Westmere: ok"

if [ -z "$datasets" ] || [ ! -d "$datasets/baxter_fabl" ]; then
  echo "portable_cpu: the Baxter evaluation skipped: no baxter_fabl in '${datasets}'"
  exit 0
fi
# The default recipe, fixed hyperparameters: training, the streaming-free classifier and the dispatched
# column products, on both CPUs.
args=(-q eval --dataset baxter --data "$datasets/baxter_fabl" --recipe default --json)
accuracy() { /usr/bin/python3 -c 'import json,sys; d=json.load(sys.stdin); print("%.6f %.6f" % (d["mean_class_accuracy"], d["overall_accuracy"]))'; }
native=$("$fabl" "${args[@]}" | accuracy) || fail "native fabl eval"
old=$(emulated "$fabl" "${args[@]}" | accuracy) || fail "fabl eval under qemu -cpu Westmere"
echo "portable_cpu: Baxter, default recipe: native $native, Westmere $old (mean class, overall %)"
[ "$native" = "$old" ] || fail "the accuracies differ"
echo "portable_cpu: passed"
