#!/usr/bin/env bash
# Builds test/consumer (a user's CMake project) against the installed packages with find_package only,
# and runs what it built. Usage: consumer_project.sh INSTALL_ROOT   (the colcon install folder)
set -euo pipefail
install_root=$(cd "$1" && pwd)
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
prefix="$install_root/fabl_core;$install_root/fabl_idl;$install_root/fabl_dds_node;$install_root/fabl_baxter_bridge"
cmake -S "$here/consumer" -B "$work/build" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release > "$work/configure.log" ||
  { cat "$work/configure.log"; exit 1; }
cmake --build "$work/build" -j 2 > "$work/build.log" 2>&1 || { tail -40 "$work/build.log"; exit 1; }
cd "$work/build"
./classify_one
./read_and_train
./convert_and_plan
echo "consumer_project: built against $install_root with find_package, 3 programs ran"
