#!/usr/bin/env bash
# The three protocols on which changes to the default recipe are decided, made of training subjects only
# (no test subject of any test protocol in the README is touched): leave one subject out on MSR Action3D
# cs20's 5 training subjects (1,3,5,7,9), on UTKinect's odd subjects and on its even subjects. Prints each
# mean class accuracy, so that a change can be compared with the default (fabl_core/README.md's tables).
# Usage: scripts/dev_protocols.sh [fabl eval options...]   e.g. --temporal-crop 0.2
# The data: $FABL_DATASETS or ../shared/datasets; skips with a message when a data set is absent.
# Uses the installed fabl (scripts/build.sh first), or the one in $FABL.
set -euo pipefail
cd "$(dirname "$0")/.."
datasets="${FABL_DATASETS:-../shared/datasets}"
fabl="${FABL:-install/fabl_core/bin/fabl}"
if [ ! -x "$fabl" ]; then
  echo "dev_protocols.sh: no fabl at $fabl: run scripts/build.sh first (or set FABL)" >&2
  exit 1
fi
for d in msr_action3d utkinect; do
  if [ ! -d "$datasets/$d" ]; then
    echo "dev_protocols.sh: skipped: no $d in $datasets (set FABL_DATASETS to the folder holding it)"
    exit 0
  fi
done
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$fabl" -q eval --dataset msr --data "$datasets/msr_action3d" --subjects 1,3,5,7,9 --protocol loso --json "$@" > "$out/msr.json"
"$fabl" -q eval --dataset utkinect --data "$datasets/utkinect" --subjects 1,3,5,7,9 --protocol loso --json "$@" > "$out/odd.json"
"$fabl" -q eval --dataset utkinect --data "$datasets/utkinect" --subjects 2,4,6,8,10 --protocol loso --json "$@" > "$out/even.json"
# Debian's python3: the first python3 on PATH may be another interpreter.
/usr/bin/python3 - "$out" <<'EOF'
import json, sys
names = {"msr": "MSR cs20 training subjects", "odd": "UTKinect odd subjects", "even": "UTKinect even subjects"}
row = [f"{names[k]}: {json.load(open(f'{sys.argv[1]}/{k}.json'))['mean_class_accuracy']:.2f} %" for k in names]
print(" | ".join(row))
EOF
