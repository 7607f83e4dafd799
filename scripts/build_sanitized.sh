#!/usr/bin/env bash
# The sanitized build of the workspace: fabl_core, fabl_idl, fabl_dds_node and fabl_baxter_bridge with clang,
# AddressSanitizer, UndefinedBehaviorSanitizer (any report is fatal) and libFuzzer's coverage, their unit
# tests and fuzz targets, each package installed into build_sanitize/install for the next. Apart from the
# colcon build (build/, install/). Used by scripts/test_sanitizers.sh and scripts/fuzz.sh.
# Usage: scripts/build_sanitized.sh   (needs scripts/install_deps.sh: clang, libclang-rt-14-dev)
set -euo pipefail
cd "$(dirname "$0")/.."
build=$PWD/build_sanitize
prefix=$build/install
mkdir -p "$build"
flags="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
common=(-DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo
  "-DCMAKE_CXX_FLAGS=$flags" "-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=address,undefined"
  "-DCMAKE_INSTALL_PREFIX=$prefix" "-DCMAKE_PREFIX_PATH=$prefix" -DFABL_BUILD_BENCHMARKS=OFF)
echo "[sanitized build] clang, ASan + UBSan, in $build (logs: $build/<package>.log)"
for pkg in fabl_core fabl_idl fabl_dds_node fabl_baxter_bridge; do
  options=(-DFABL_FUZZ=ON)
  [ "$pkg" = fabl_idl ] && options=()
  if ! { cmake -S "$pkg" -B "$build/$pkg" "${common[@]}" "${options[@]}" && cmake --build "$build/$pkg" -j 2 --target install; } \
    > "$build/$pkg.log" 2>&1; then
    tail -40 "$build/$pkg.log"
    echo "[sanitized build] $pkg failed" >&2
    exit 1
  fi
done
