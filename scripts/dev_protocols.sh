#!/usr/bin/env bash
# The six protocols on which changes to the default recipe are decided, made of training subjects only
# (no test subject of any test protocol in the README is touched): leave one subject out on MSR Action3D
# cs20's 5 training subjects (1,3,5,7,9), on UTKinect's odd subjects and on its even subjects; and, on the
# same 5 MSR subjects, within each of the AS1, AS2 and AS3 action subsets (--actions). Prints each mean
# class accuracy, so that a change can be compared with the default (fabl_core/README.md's tables).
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
# MSR's AS1-3 action subsets (Li et al. 2010), on the training subjects only.
as_actions=("2,3,5,6,10,13,18,20" "1,4,7,8,9,11,12,14" "6,14,15,16,17,18,19,20")
for i in 0 1 2; do
  "$fabl" -q eval --dataset msr --data "$datasets/msr_action3d" --subjects 1,3,5,7,9 --actions "${as_actions[$i]}" \
    --protocol loso --json "$@" > "$out/as$((i + 1)).json"
done
# Debian's python3: the first python3 on PATH may be another interpreter.
/usr/bin/python3 - "$out" <<'EOF'
import json, sys
names = {"msr": "MSR cs20 training subjects", "odd": "UTKinect odd subjects", "even": "UTKinect even subjects",
         "as1": "AS1", "as2": "AS2", "as3": "AS3"}
acc = {k: json.load(open(f"{sys.argv[1]}/{k}.json"))["mean_class_accuracy"] for k in names}
print(" | ".join(f"{names[k]}: {acc[k]:.2f} %" for k in ["msr", "odd", "even"]))
print("MSR training subjects within " + " | ".join(f"{names[k]}: {acc[k]:.2f} %" for k in ["as1", "as2", "as3"]) +
      f" (mean {sum(acc[k] for k in ['as1', 'as2', 'as3']) / 3:.2f} %)")
EOF
