#!/usr/bin/env bash
# The main job: builds the workspace, then evaluates FABL on the paper's Baxter data (2-fold
# cross-subject): the paper's reproduction with its confusion matrix, then the ablations under the
# paper's settings and under the project's defaults. Skips with a message when the data are absent.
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
echo; echo "== The project's defaults: ranges fitted on the training subject only, fitted intercept =="
run eval --dataset baxter --data "$data" --ablations
