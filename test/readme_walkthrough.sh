#!/usr/bin/env bash
# Runs the README's "Teach the robot new gestures" walk-through, the very block between its
# walkthrough:begin and walkthrough:end markers, from the workspace root: record -> label -> train ->
# reload -> recognised. Fails when any command of it fails or its last check finds nothing.
# Usage: test/readme_walkthrough.sh [README]
set -eo pipefail
cd "$(dirname "$0")/.."
readme="${1:-README.md}"
block=$(sed -n '/<!-- walkthrough:begin/,/<!-- walkthrough:end -->/p' "$readme" | sed -n '/^```bash$/,/^```$/p' | sed '1d;$d')
if [ -z "$block" ]; then echo "readme_walkthrough: no walk-through block in $readme" >&2; exit 1; fi
workspace=$(pwd)
script=$(mktemp)
trap 'rm -f "$script"; jobs -p | xargs -r kill 2>/dev/null || true' EXIT
printf '%s\n' "$block" > "$script"
# The block's first line sources install/setup.bash relative to the workspace; it then works in a temporary
# folder of its own.
cd "$workspace"
bash -eo pipefail -x "$script"
echo "readme_walkthrough: the walk-through ran to its end"
