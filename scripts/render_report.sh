#!/usr/bin/env bash
# Renders the SVGs of a `fabl eval --report DIR` folder to PNG with headless Chromium (Debian package
# chromium, installed on demand), to check that they display in a browser.
# Usage: scripts/render_report.sh DIR
set -euo pipefail
dir="${1:?usage: scripts/render_report.sh REPORT_DIR}"
command -v chromium >/dev/null || { apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends chromium; }
for svg in "$dir"/*.svg; do
  profile=$(mktemp -d)
  # The flags keep Chromium off the network (no background services, no updates).
  chromium --headless --no-sandbox --disable-gpu --disable-quic --no-first-run --disable-background-networking \
    --disable-component-update --disable-sync --user-data-dir="$profile" --window-size=820,900 \
    --screenshot="${svg%.svg}.png" "file://$(realpath "$svg")" >/dev/null 2>&1
  rm -rf "$profile"
  echo "rendered ${svg%.svg}.png"
done
