#!/usr/bin/env bash
# Installs missing Debian packages, then builds the colcon workspace (Release, 2 parallel jobs).
# Usage: scripts/build.sh [extra colcon build arguments]
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install_deps.sh
# colcon and its extensions are Debian's, installed for /usr/bin/python3; a python3 earlier on PATH
# (e.g. pyenv) lacks them, so call the interpreter explicitly.
export MAKEFLAGS="-j2"
/usr/bin/python3 -m colcon build --base-paths . --parallel-workers 1 \
  --event-handlers console_cohesion+ "$@"
# colcon exits 0 when it finds no packages: make that an error.
for pkg in fabl_core fabl_idl fabl_dds_node fabl_baxter_bridge fabl_workspace_tests; do
  if [ ! -d "install/$pkg" ]; then
    echo "build.sh: package $pkg was not built (is python3-colcon-recursive-crawl installed?)" >&2
    exit 1
  fi
done
