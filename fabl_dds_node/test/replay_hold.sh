#!/usr/bin/env bash
# fabl_replay --hold S: between a person's comma-joined recordings, rate x S frames of the last pose; none
# after the last recording, none without --hold, and a negative hold is an error naming the option.
# Usage: replay_hold.sh FABL_REPLAY
set -euo pipefail
replay="$1"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# Two recordings in the Baxter format (frame joint x y z), 15 joints: 3 frames and 2 frames.
recording() {
  for ((f = 1; f <= $1; ++f)); do for ((j = 1; j <= 15; ++j)); do echo "$f $j 0.$f 0.$j 1.0"; done; done
}
recording 3 > "$work/a.txt"
recording 2 > "$work/b.txt"
published() {
  ROS_LOCALHOST_ONLY=1 ROS_DOMAIN_ID=95 "$replay" --format baxter --fast --wait-for-subscribers 0 "$@" 2>&1 |
    sed -n 's/.*published \([0-9]*\) frames.*/\1/p'
}
check() {
  if [ "$1" != "$2" ]; then echo "FAIL: $3: published '$1' frames, expected $2"; exit 1; fi
  echo "ok: $3: $1 frames"
}
check "$(published "$work/a.txt,$work/b.txt")" 5 "no hold"
check "$(published --hold 1 "$work/a.txt,$work/b.txt")" 35 "--hold 1 at 30 Hz"
check "$(published --hold 0.5 --rate 10 "$work/a.txt,$work/b.txt,$work/a.txt")" 18 "--hold 0.5 at 10 Hz, three recordings"
check "$(published --hold 2 "$work/a.txt")" 3 "one recording: nothing held after it"
if out=$("$replay" --hold -1 "$work/a.txt" 2>&1); then echo "FAIL: --hold -1 accepted"; exit 1; fi
case "$out" in *--hold*) echo "ok: --hold -1 rejected: $out" ;; *) echo "FAIL: error does not name --hold: $out"; exit 1 ;; esac
