#!/usr/bin/env bash
# DDS demo: trains a model on Baxter subject 1, starts fabl_dds_node, and replays subject 2 performing
# gestures one after another (two persons at once) at the recorded 30 Hz; the node prints each person's
# recognised behaviour as it changes. All traffic stays on 127.0.0.1.
# Usage: scripts/run_dds_demo.sh [DATASETS_DIR]   (default: $FABL_DATASETS or ../shared/datasets)
set -euo pipefail
cd "$(dirname "$0")/.."
datasets="${1:-${FABL_DATASETS:-../shared/datasets}}"
data="$datasets/baxter_fabl"
if [ ! -d "$data" ]; then
  echo "run_dds_demo.sh: skipped: no Baxter data in $data"
  exit 0
fi
scripts/build.sh >/dev/null
export ROS_LOCALHOST_ONLY=1 ROS_DOMAIN_ID="${ROS_DOMAIN_ID:-42}"
work=$(mktemp -d)
trap 'kill $node_pid 2>/dev/null || true; rm -rf "$work"' EXIT
install/fabl_core/bin/fabl -q train --data "$data" --subjects 1 -o "$work/model.yaml"
install/fabl_dds_node/bin/fabl_dds_node --config config/fabl_dds_node.yaml -p model:="$work/model.yaml" -p stride:=15 &
node_pid=$!
# Person 1: right arm up, right pour, right serve, right arm down; person 2: the left-hand gestures.
p1="$data/s2_a1_e3.txt,$data/s2_a3_e3.txt,$data/s2_a5_e3.txt,$data/s2_a7_e3.txt"
p2="$data/s2_a2_e5.txt,$data/s2_a4_e5.txt,$data/s2_a6_e5.txt,$data/s2_a8_e5.txt"
echo "[demo] replaying: person 1 = right arm up, right pour, right serve, right arm down;" \
     "person 2 = left arm up, left pour, left serve, left arm down"
install/fabl_dds_node/bin/fabl_replay --format baxter "$p1" "$p2"
sleep 2   # person_timeout: let the node report both persons gone
kill -INT $node_pid
wait $node_pid
