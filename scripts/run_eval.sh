#!/usr/bin/env bash
# The main job: builds the workspace, then evaluates FABL on the paper's Baxter data (2-fold
# cross-subject): the paper's reproduction with its confusion matrix, the ablations, the paper's recipe
# without test-subject ranges, the default recipe with inner cross-validation; then MSR Action3D (cs20 and
# AS1-3) and UTKinect (leave one subject out), each when its folder is there.
# Skips with a message when the data are absent.
# Usage: scripts/run_eval.sh [DATASETS_DIR]   (default: $FABL_DATASETS or ../shared/datasets)
set -euo pipefail
cd "$(dirname "$0")/.."
datasets="${1:-${FABL_DATASETS:-../shared/datasets}}"
scripts/build.sh >/dev/null
fabl="install/fabl_core/bin/fabl -q"
if [ ! -d "$datasets/baxter_fabl" ]; then
  echo "run_eval.sh: skipped: no Baxter data in $datasets/baxter_fabl (pass the folder holding baxter_fabl/)"
  exit 0
fi
data="$datasets/baxter_fabl"
paper=(--recipe paper --ranges "$datasets/baxter_fabl_ranges.csv" --gamma-joint 0.1 --gamma-modality 1 --intercept paper)
run() { echo; echo "\$ fabl $*"; $fabl "$@"; }
echo "== Reproduction of the paper (authors' ranges and intercept; paper: 77.19 %) =="
run eval --dataset baxter --data "$data" "${paper[@]}"
echo; echo "== Ablations with the paper's settings (paper: feature only 76.56 %, body part only 76.25 %) =="
run eval --dataset baxter --data "$data" "${paper[@]}" --ablations
echo; echo "== The paper's recipe with ranges fitted on the training subject only and the fitted intercept =="
run eval --dataset baxter --data "$data" --recipe paper --ablations
echo; echo "== The default recipe, gammas and pyramid depth chosen inside the training subject (--select) =="
run eval --dataset baxter --data "$data" --recipe default --select
msr="$datasets/msr_action3d"
if [ -d "$msr" ]; then
  echo; echo "== MSR Action3D, cross-subject over all 20 actions (cs20): paper recipe, then default recipe =="
  run eval --dataset msr --data "$msr" --recipe paper --intercept paper
  run eval --dataset msr --data "$msr" --recipe default
  echo; echo "== MSR Action3D AS1, AS2, AS3 and their mean: the default recipe (no flags) =="
  run eval --dataset msr --data "$msr" --protocol as
fi
utk="$datasets/utkinect"
if [ -d "$utk" ]; then
  echo; echo "== UTKinect-Action3D, leave one subject out: paper recipe, then default recipe =="
  run eval --dataset utkinect --data "$utk" --recipe paper
  run eval --dataset utkinect --data "$utk" --recipe default
fi
