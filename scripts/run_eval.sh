#!/usr/bin/env bash
# The main job: builds the workspace, then evaluates FABL on the paper's Baxter data (2-fold
# cross-subject): the paper's reproduction, the project's default settings, and the ablations.
# Skips with a message when ../shared/datasets is absent.
# Usage: scripts/run_eval.sh [DATASETS_DIR]   (default: ../shared/datasets)
set -euo pipefail
cd "$(dirname "$0")/.."
datasets="${1:-${FABL_DATASETS:-../shared/datasets}}"
scripts/build.sh
fabl=install/fabl_core/bin/fabl
if [ ! -d "$datasets/baxter_fabl" ]; then
  echo "run_eval.sh: skipped: no Baxter data in $datasets/baxter_fabl (pass the folder holding baxter_fabl/)"
  exit 0
fi
data="$datasets/baxter_fabl"
set -x
# Reproduction of the paper: the authors' ranges, their intercept and gammas.
"$fabl" eval --dataset baxter --data "$data" --recipe paper --ranges "$datasets/baxter_fabl_ranges.csv" \
  --gamma-joint 0.1 --gamma-modality 1 --intercept paper --ablations
# The project's defaults: ranges fitted on the training subject only, fitted intercept.
"$fabl" eval --dataset baxter --data "$data" --ablations
